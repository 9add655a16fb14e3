#include "fido/sim/benchmark_tasks.h"

#include <algorithm>
#include <array>
#include <cmath>

#include "task_support.h"

namespace fido::sim {

FlashTask::FlashTask() : spec_(detail::make_spec("flash", 1, {0.0}, {1.0})) { reset(0); }

void FlashTask::reset(std::uint64_t seed) {
  rng_.reseed(seed);
  world_ = World{};
  world_.ambient_light = rng_.uniform();
}

void FlashTask::set_light(double intensity) { world_.ambient_light = intensity; }

std::vector<double> FlashTask::observe() const { return {world_.ambient_light}; }

double FlashTask::step(std::span<const double> action) {
  std::array<double, 1> b{};
  detail::checked_action(action, spec_, "step", b);
  const double reward = 1.0 - std::abs(b[0] - world_.ambient_light);
  world_.outputs.led = {b[0], b[0], b[0]};
  world_.ambient_light = rng_.uniform();
  return reward;
}

bool FlashTask::solved(const Learner& learner) const {
  constexpr int kLevels = 11;  // v = 0, 0.1, ..., 1
  double error = 0.0;
  for (int i = 0; i < kLevels; ++i) {
    const std::array<double, 1> v{i / 10.0};
    std::array<double, 1> b{};
    detail::checked_action(learner.best_action(v), spec_, "best_action", b);
    error += std::abs(b[0] - v[0]);
  }
  return error / kLevels <= 0.1;
}

}  // namespace fido::sim
