// Thing One's tasks (the paper's Table 3): stay-still and drive-to-point.
#include <algorithm>
#include <array>
#include <cmath>

#include "fido/sim/hardware_tasks.h"
#include "fido/sim/sensors.h"
#include "task_support.h"

namespace fido::sim {
namespace {

constexpr std::size_t kPlacements = kEvaluationPlacements;

// stay-still
constexpr double kYawRateScale = 0.6;       // rad/step: both wheels opposite at full speed
constexpr double kAccelerationScale = 30.0;  // px/step²: full speed from rest in one step
constexpr double kStillMotionScale = 0.5;    // motion (fraction of full speed) that earns -1
constexpr double kStillTolerance = 20.0;     // px over a trial: what a person calls still

// drive-to-point
constexpr double kPointRadius = 750.0;  // px: robot and point within 0.75 m of one another
constexpr double kPointReach = 100.0;   // px: a trial ends within 10 cm of the point
constexpr double kPointRewardScale = 30.0;  // px: the largest forward step at nominal gain
constexpr std::size_t kPointActionsPerReward = 4;  // §5.2.1: every fourth action is rewarded
constexpr int kPointEvaluationSteps = 80;

// The robot's path length over a step with both wheels' contributions: the centre's displacement
// plus half the wheelbase times the turn.
double wheel_travel(const ThingOne& robot, const Pose& before) {
  const Pose& after = robot.world().robot;
  return norm(after.position - before.position) +
         0.5 * robot.config().wheelbase * std::abs(wrap_angle(after.heading - before.heading));
}

std::vector<double> stay_still_state(const ThingOneReading& r) {
  return {r.light, r.yaw_rate / kYawRateScale, r.forward_acceleration / kAccelerationScale,
          r.microphone};
}

StayStillTask::Placement draw_ambience(Rng& rng) {
  return {rng.uniform(0.2, 0.8), rng.uniform(0.05, 0.3)};
}

void set_ambience(ThingOne& robot, const StayStillTask::Placement& p) {
  robot.world().ambient_light = p.light;
  robot.world().ambient_sound = p.sound;
  robot.place({});
}

std::array<double, 2> drive_to_point_state(const ThingOne& robot, Vec2 target) {
  const Vec2 b = target_bearing(robot.world().robot, target);
  return {b.x, b.y};
}

Vec2 draw_point(Rng& rng) {
  for (;;) {
    const double r = kPointRadius * std::sqrt(rng.uniform());
    const double angle = 2.0 * kPi * rng.uniform();
    if (r > kPointReach) return r * unit(angle);
  }
}

}  // namespace

// --- stay-still ---------------------------------------------------------------------------------

double StayStillTask::motion(const ThingOne& robot, const Pose& before) {
  return wheel_travel(robot, before) / robot.config().max_speed;
}

StayStillTask::StayStillTask(const ThingOneConfig& robot)
    : config_(robot),
      spec_(detail::make_spec("stay-still", 4, {-1.0, -1.0}, {1.0, 1.0})),
      robot_(robot, 0) {
  spec_.paper = {"Table 3: Thing One", "Stay Still", 3.0, 1.0, 80.0};
  Rng evaluation(kEvaluationSeed);
  for (Placement& p : evaluation_) p = draw_ambience(evaluation);
  reset(0);
}

void StayStillTask::reset(std::uint64_t seed) {
  robot_ = ThingOne(config_, seed);
  rng_.reseed(detail::stream_seed(seed, 1));
  trials_ = 0;
  start_trial();
}

void StayStillTask::start_trial() {
  set_ambience(robot_, draw_ambience(rng_));
  steps_in_trial_ = 0;
}

std::vector<double> StayStillTask::observe() const { return stay_still_state(robot_.reading()); }

double StayStillTask::step(std::span<const double> action) {
  std::array<double, 2> wheels{};
  detail::checked_action(action, spec_, "step", wheels);
  const Pose before = robot_.world().robot;
  robot_.step(wheels);
  const double m = motion(robot_, before);
  if (++steps_in_trial_ == kTrialSteps) {
    ++trials_;
    start_trial();
  }
  return 1.0 - 2.0 * std::min(1.0, m / kStillMotionScale);
}

bool StayStillTask::solved(const Learner& learner) const {
  return detail::enough_successes(kPlacements, kPlacements, [&](std::size_t i) {
    ThingOne robot = robot_;
    robot.reseed_noise(kEvaluationSeed + 1 + i);
    set_ambience(robot, evaluation_[i]);
    double travel = 0.0;
    for (std::size_t t = 0; t < kTrialSteps; ++t) {
      std::array<double, 2> wheels{};
      detail::checked_action(learner.best_action(stay_still_state(robot.reading())), spec_,
                             "best_action", wheels);
      const Pose before = robot.world().robot;
      robot.step(wheels);
      travel += wheel_travel(robot, before);
      if (travel > kStillTolerance) return false;
    }
    return true;
  });
}

// --- drive-to-point -----------------------------------------------------------------------------

DriveToPointTask::DriveToPointTask(const ThingOneConfig& robot)
    : config_(robot),
      spec_(detail::make_spec("drive-to-point", 2, {-1.0, -1.0}, {1.0, 1.0})),
      robot_(robot, 0) {
  spec_.actions_per_reward = kPointActionsPerReward;
  spec_.paper = {"Table 3: Thing One", "Drive to Point", 18.0, 4.0, 307.0};
  Rng evaluation(kEvaluationSeed);
  for (Placement& p : evaluation_) {
    p.robot = {{}, detail::draw_heading(evaluation)};
    p.target = draw_point(evaluation);
  }
  reset(0);
}

void DriveToPointTask::reset(std::uint64_t seed) {
  robot_ = ThingOne(config_, seed);
  rng_.reseed(detail::stream_seed(seed, 1));
  trials_ = 0;
  start_trial();
}

void DriveToPointTask::start_trial() {
  const Pose robot{{}, detail::draw_heading(rng_)};
  place(robot, draw_point(rng_));
}

void DriveToPointTask::place(const Pose& robot, Vec2 target) {
  robot_.world().target = {target, kPointReach, true};
  robot_.place(robot);
}

double DriveToPointTask::distance() const { return detail::target_distance(robot_.world()); }

std::vector<double> DriveToPointTask::observe() const {
  const auto s = drive_to_point_state(robot_, robot_.world().target.position);
  return {s.begin(), s.end()};
}

double DriveToPointTask::step(std::span<const double> action) {
  std::array<double, 2> wheels{};
  detail::checked_action(action, spec_, "step", wheels);
  const double before = distance();
  robot_.step(wheels);
  const double after = distance();
  if (after <= kPointReach) {
    ++trials_;
    start_trial();
  }
  return (before - after) / kPointRewardScale;
}

bool DriveToPointTask::solved(const Learner& learner) const {
  return detail::enough_successes(kPlacements, kEvaluationSuccesses, [&](std::size_t i) {
    const Placement& p = evaluation_[i];
    ThingOne robot = robot_;
    robot.reseed_noise(kEvaluationSeed + 1 + i);
    robot.place(p.robot);
    for (int t = 0; t < kPointEvaluationSteps; ++t) {
      std::array<double, 2> wheels{};
      detail::checked_action(learner.best_action(drive_to_point_state(robot, p.target)), spec_,
                             "best_action", wheels);
      robot.step(wheels);
      if (norm(p.target - robot.world().robot.position) <= kPointReach) return true;
    }
    return false;
  });
}

}  // namespace fido::sim

namespace fido::sim {

// --- What the training page shows ---------------------------------------------------------------

SceneView StayStillTask::scene_view() const {
  SceneView view;
  view.centre = robot_.world().robot.position;
  view.radius = 300.0;
  view.wheels_plugged = detail::plugged(robot_.motors());
  view.shows_light = true;  // each trial's ambient light is part of the state
  return view;
}

bool StayStillTask::unplug_motor(std::size_t motor) {
  robot_.motors().unplug(motor);
  return true;
}

SceneView DriveToPointTask::scene_view() const {
  SceneView view;
  view.radius = 800.0;  // targets lie within 750 px
  view.wheels_plugged = detail::plugged(robot_.motors());
  view.draggable = {"target"};
  return view;
}

bool DriveToPointTask::move_object(std::string_view object, Vec2 position) {
  if (object != "target" && object != "beacon") return false;
  detail::move_target(robot_.world(), position, spec_.name);
  return true;
}

bool DriveToPointTask::unplug_motor(std::size_t motor) {
  robot_.motors().unplug(motor);
  return true;
}

}  // namespace fido::sim
