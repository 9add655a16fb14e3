#include "fido/sim/benchmark_tasks.h"

#include <algorithm>
#include <array>
#include <cmath>

#include "fido/sim/kinematics.h"
#include "task_support.h"

namespace fido::sim {
namespace {

constexpr double kStateScale = 150.0;   // px: s/150 is clamped into [-1, 1]
constexpr double kRewardScale = 30.0;   // px: the largest step
constexpr double kMinOffset = 100.0;    // px: placements' |s| lies in [kMinOffset, kMaxOffset]
constexpr double kMaxOffset = 300.0;
constexpr int kEvaluationSteps = 80;

// The line is the x-axis with direction +x: s = y, ψ = heading.
std::array<double, 4> line_state(const Pose& robot, double noise) {
  return {std::clamp(robot.position.y / kStateScale, -1.0, 1.0), std::cos(robot.heading),
          std::sin(robot.heading), noise};
}

Pose drive(const Pose& robot, const std::array<double, 2>& wheels) {
  return differential_step(robot, kWheelSpeed * wheels[0], kWheelSpeed * wheels[1], kWheelbase);
}

double line_reward(const Pose& before, const Pose& after) {
  const double nearing = std::abs(before.position.y) - std::abs(after.position.y);
  const double progress = after.position.x - before.position.x;
  return 0.5 * nearing / kRewardScale + 0.5 * progress / kRewardScale;
}

Pose draw_placement(Rng& rng) {
  const double offset = rng.uniform(kMinOffset, kMaxOffset);
  const double side = rng.coin() ? 1.0 : -1.0;
  return {{0.0, side * offset}, detail::draw_heading(rng)};
}

// noisy-line's evaluation input for placement i: a stream of its own, so that each placement
// sees the same inputs however long the others ran.
Rng evaluation_noise(std::size_t placement) { return Rng(kEvaluationSeed + 1 + placement); }

}  // namespace

LineTask::LineTask(bool noisy)
    : noisy_(noisy),
      spec_(detail::make_spec(noisy ? "noisy-line" : "line", noisy ? 4 : 3, {-1.0, -1.0},
                              {1.0, 1.0})) {
  Rng evaluation(kEvaluationSeed);
  for (Pose& p : evaluation_placements_) p = draw_placement(evaluation);
  world_.line = {{0.0, 0.0}, 0.0, true};
  world_.trail_capacity = 200;
  reset(0);
}

void LineTask::reset(std::uint64_t seed) {
  rng_.reseed(seed);
  trials_ = 0;
  start_trial();
  noise_ = noisy_ ? rng_.uniform(-1.0, 1.0) : 0.0;
}

void LineTask::start_trial() { place(draw_placement(rng_)); }

void LineTask::place(const Pose& robot) {
  world_.robot = {robot.position, wrap_angle(robot.heading)};
  world_.motion = {};
  window_ = {};
  world_.trail.clear();
  world_.record_trail();
}

std::vector<double> LineTask::observe() const {
  const auto s = line_state(world_.robot, noise_);
  return {s.begin(), s.begin() + static_cast<std::ptrdiff_t>(spec_.state_dims)};
}

double LineTask::step(std::span<const double> action) {
  std::array<double, 2> wheels{};
  detail::checked_action(action, spec_, "step", wheels);
  const Pose before = world_.robot;
  world_.robot = drive(before, wheels);
  const Vec2 velocity = world_.robot.position - before.position;
  world_.motion = {velocity, velocity - world_.motion.velocity,
                   wrap_angle(world_.robot.heading - before.heading)};
  world_.outputs.motors = {wheels[0], wheels[1]};
  world_.record_trail();
  const double reward = line_reward(before, world_.robot);
  if (window_.record(world_.robot.position.y, velocity.x)) {
    ++trials_;
    start_trial();
  }
  if (noisy_) noise_ = rng_.uniform(-1.0, 1.0);
  return reward;
}

bool LineTask::solved(const Learner& learner) const {
  return detail::enough_successes(kEvaluationPlacements, kEvaluationSuccesses, [&](std::size_t i) {
    Rng noise = evaluation_noise(i);
    Pose robot = evaluation_placements_[i];
    Window window;
    double input = noisy_ ? noise.uniform(-1.0, 1.0) : 0.0;
    for (int t = 0; t < kEvaluationSteps; ++t) {
      const auto state = line_state(robot, input);
      std::array<double, 2> wheels{};
      detail::checked_action(learner.best_action(std::span<const double>(state.data(),
                                                                          spec_.state_dims)),
                             spec_, "best_action", wheels);
      const Pose before = robot;
      robot = drive(before, wheels);
      if (window.record(robot.position.y, robot.position.x - before.position.x)) return true;
      if (noisy_) input = noise.uniform(-1.0, 1.0);
    }
    return false;
  });
}

}  // namespace fido::sim
