#include "wheeled.h"

#include <algorithm>

namespace fido::sim::detail {

void place_at_rest(World& world, Motors& motors, const Pose& pose) {
  world.robot = {pose.position, wrap_angle(pose.heading)};
  world.motion = {};
  world.trail.clear();
  world.record_trail();
  motors.stop();
}

void command_motors(World& world, Motors& motors, std::span<const double> commands) {
  motors.command(commands);
  world.outputs.motors.resize(commands.size());
  for (std::size_t i = 0; i < commands.size(); ++i) {
    world.outputs.motors[i] = std::clamp(commands[i], -1.0, 1.0);
  }
}

void record_motion(World& world, const Pose& before, const Pose& after) {
  const Vec2 velocity = after.position - before.position;
  world.motion.acceleration = velocity - world.motion.velocity;
  world.motion.velocity = velocity;
  world.motion.turn = wrap_angle(after.heading - before.heading);
  world.robot = after;
  world.record_trail();
}

}  // namespace fido::sim::detail
