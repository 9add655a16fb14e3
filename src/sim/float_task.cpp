#include "fido/sim/benchmark_tasks.h"

#include <array>
#include <cmath>

#include "fido/sim/kinematics.h"
#include "task_support.h"

namespace fido::sim {
namespace {

constexpr double kMaxSpeed = 30.0;          // px/step per axis
constexpr double kRewardScale = 42.43;      // px: the largest step, 30·√2 (docs/benchmark.md)
constexpr int kEvaluationSteps = 60;

std::array<double, 2> float_state(Vec2 robot, Vec2 target) {
  const Vec2 d = target - robot;
  const double n = norm(d);
  if (n == 0.0) return {1.0, 0.0};
  return {d.x / n, d.y / n};
}

}  // namespace

FloatTask::FloatTask()
    : spec_(detail::make_spec("float", 2, {-kMaxSpeed, -kMaxSpeed}, {kMaxSpeed, kMaxSpeed})) {
  Rng evaluation(kEvaluationSeed);
  for (Vec2& target : evaluation_targets_) target = detail::draw_target(evaluation, {});
  world_.trail_capacity = 200;
  reset(0);
}

void FloatTask::reset(std::uint64_t seed) {
  rng_.reseed(seed);
  trials_ = 0;
  start_trial();
}

void FloatTask::start_trial() {
  place({}, detail::draw_target(rng_, {}));
}

void FloatTask::place(Vec2 robot, Vec2 target) {
  world_.robot = {robot, 0.0};
  world_.motion = {};
  world_.target.position = target;
  world_.target.radius = detail::kReachDistance;
  world_.target.present = true;
  world_.trail.clear();
  world_.record_trail();
}

double FloatTask::distance() const { return detail::target_distance(world_); }

void FloatTask::move_target(Vec2 target) { detail::move_target(world_, target, spec_.name); }

bool FloatTask::move_object(std::string_view object, Vec2 position) {
  if (object != "target" && object != "beacon") return false;
  move_target(position);
  return true;
}

std::vector<double> FloatTask::observe() const {
  const auto s = float_state(world_.robot.position, world_.target.position);
  return {s.begin(), s.end()};
}

double FloatTask::step(std::span<const double> action) {
  std::array<double, 2> v{};
  detail::checked_action(action, spec_, "step", v);
  const double before = distance();
  const Pose previous = world_.robot;
  world_.robot = holonomic_step(previous, {v[0], v[1]});
  world_.motion.acceleration = (world_.robot.position - previous.position) - world_.motion.velocity;
  world_.motion.velocity = world_.robot.position - previous.position;
  world_.outputs.motors = {v[0] / kMaxSpeed, v[1] / kMaxSpeed};
  world_.record_trail();
  const double after = distance();
  if (after <= detail::kReachDistance) {
    ++trials_;
    start_trial();
  }
  return (before - after) / kRewardScale;
}

bool FloatTask::solved(const Learner& learner) const {
  return detail::enough_successes(kEvaluationPlacements, kEvaluationSuccesses, [&](std::size_t i) {
    const Vec2 target = evaluation_targets_[i];
    Vec2 robot{};
    for (int t = 0; t < kEvaluationSteps; ++t) {
      std::array<double, 2> v{};
      detail::checked_action(learner.best_action(float_state(robot, target)), spec_,
                             "best_action", v);
      robot += Vec2{v[0], v[1]};
      if (norm(target - robot) <= detail::kReachDistance) return true;
    }
    return false;
  });
}

}  // namespace fido::sim
