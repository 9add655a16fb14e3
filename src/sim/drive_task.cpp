#include "fido/sim/benchmark_tasks.h"

#include <array>
#include <cmath>

#include "fido/sim/kinematics.h"
#include "fido/sim/sensors.h"
#include "task_support.h"

namespace fido::sim {
namespace {

constexpr double kRewardScale = 30.0;  // px: the largest forward step
constexpr int kEvaluationSteps = 80;

std::array<double, 2> drive_state(const Pose& robot, Vec2 target) {
  const Vec2 b = target_bearing(robot, target);
  return {b.x, b.y};
}

Pose drive(const Pose& robot, const std::array<double, 2>& wheels) {
  return differential_step(robot, kWheelSpeed * wheels[0], kWheelSpeed * wheels[1], kWheelbase);
}

}  // namespace

DriveTask::DriveTask() : spec_(detail::make_spec("drive", 2, {-1.0, -1.0}, {1.0, 1.0})) {
  Rng evaluation(kEvaluationSeed);
  for (Placement& p : evaluation_placements_) {
    p.robot = {{}, detail::draw_heading(evaluation)};
    p.target = detail::draw_target(evaluation, {});
  }
  world_.trail_capacity = 200;
  reset(0);
}

void DriveTask::reset(std::uint64_t seed) {
  rng_.reseed(seed);
  trials_ = 0;
  start_trial();
}

void DriveTask::start_trial() {
  const Pose robot{{}, detail::draw_heading(rng_)};
  place(robot, detail::draw_target(rng_, {}));
}

void DriveTask::place(const Pose& robot, Vec2 target) {
  world_.robot = {robot.position, wrap_angle(robot.heading)};
  world_.motion = {};
  world_.target.position = target;
  world_.target.radius = detail::kReachDistance;
  world_.target.present = true;
  world_.trail.clear();
  world_.record_trail();
}

double DriveTask::distance() const { return detail::target_distance(world_); }

void DriveTask::move_target(Vec2 target) { detail::move_target(world_, target, spec_.name); }

bool DriveTask::move_object(std::string_view object, Vec2 position) {
  if (object != "target" && object != "beacon") return false;
  move_target(position);
  return true;
}

std::vector<double> DriveTask::observe() const {
  const auto s = drive_state(world_.robot, world_.target.position);
  return {s.begin(), s.end()};
}

double DriveTask::step(std::span<const double> action) {
  std::array<double, 2> wheels{};
  detail::checked_action(action, spec_, "step", wheels);
  const double before = distance();
  const Pose previous = world_.robot;
  world_.robot = drive(previous, wheels);
  const Vec2 velocity = world_.robot.position - previous.position;
  world_.motion = {velocity, velocity - world_.motion.velocity,
                   wrap_angle(world_.robot.heading - previous.heading)};
  world_.outputs.motors = {wheels[0], wheels[1]};
  world_.record_trail();
  const double after = distance();
  if (after <= detail::kReachDistance) {
    ++trials_;
    start_trial();
  }
  return (before - after) / kRewardScale;
}

bool DriveTask::solved(const Learner& learner) const {
  return detail::enough_successes(kEvaluationPlacements, kEvaluationSuccesses, [&](std::size_t i) {
    const Placement& p = evaluation_placements_[i];
    Pose robot = p.robot;
    for (int t = 0; t < kEvaluationSteps; ++t) {
      std::array<double, 2> wheels{};
      detail::checked_action(learner.best_action(drive_state(robot, p.target)), spec_,
                             "best_action", wheels);
      robot = drive(robot, wheels);
      if (norm(p.target - robot.position) <= detail::kReachDistance) return true;
    }
    return false;
  });
}

}  // namespace fido::sim
