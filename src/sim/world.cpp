#include "fido/sim/world.h"

namespace fido::sim {

void World::record_trail() {
  if (trail_capacity == 0) return;
  if (trail.size() >= trail_capacity) {
    trail.erase(trail.begin(), trail.begin() + static_cast<std::ptrdiff_t>(trail.size() -
                                                                           trail_capacity + 1));
  }
  trail.push_back(robot.position);
}

}  // namespace fido::sim
