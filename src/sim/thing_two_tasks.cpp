// Thing Two's tasks (the paper's Table 4): drive-straight, line-following (healthy, limping and
// the limping control) and fetch.
#include <algorithm>
#include <array>
#include <cmath>

#include "fido/sim/hardware_tasks.h"
#include "fido/sim/sensors.h"
#include "task_support.h"

namespace fido::sim {
namespace {

constexpr std::size_t kPlacements = kEvaluationPlacements;
// Full forward speed of the kiwi drive at nominal gain: wheels 1 and 2 at ∓1 give
// (2/3)·2·sin(120°)·30 = 20·√3 px/step.
constexpr double kForwardSpeed = 34.64101615137754;

// drive-straight
constexpr double kYawRateScale = 0.5;        // rad/step: all wheels at full speed turn 30/60
constexpr double kAccelerationScale = 30.0;  // px/step²
constexpr double kTurnPenaltyScale = 0.05;   // rad/step of turn that costs a whole reward
constexpr std::size_t kStraightEvaluations = 3;
constexpr double kMinStraightProgress = 0.5;  // of full speed, over a trial
constexpr double kMaxStraightSlip = 0.15;     // of the forward distance, to either side
constexpr double kMaxStraightDrift = 0.2;     // rad of heading over a trial

// line-following
constexpr double kMinOffset = 20.0;   // px: placements' |s| lies in [kMinOffset, kMaxOffset]
constexpr double kMaxOffset = 60.0;
constexpr double kMaxPlacementHeading = 0.3;  // rad either side of the line's direction
constexpr double kLineBand = 20.0;            // px: the trial-end window's band
constexpr double kLineMinProgress = 10.0;     // px/step
constexpr int kLineEvaluationSteps = 60;

// fetch
constexpr double kBallRadius = 20.0;  // px
constexpr double kMinBallDistance = 80.0, kMaxBallDistance = 220.0;  // px from the ZX sensor
constexpr double kBallFovShare = 0.8;  // placements within this share of the half field of view
constexpr double kFetchReach = 40.0;   // px from the ZX sensor: the ball is at the robot's front
constexpr int kFetchEvaluationSteps = 30;

std::array<double, 3> imu_state(const ThingTwoReading& r) {
  return {r.yaw_rate / kYawRateScale, r.acceleration.x / kAccelerationScale,
          r.acceleration.y / kAccelerationScale};
}

TrialWindow line_window() { return {kLineBand, kLineMinProgress}; }

Pose draw_line_placement(Rng& rng) {
  const double offset = rng.uniform(kMinOffset, kMaxOffset);
  const double side = rng.coin() ? 1.0 : -1.0;
  return {{0.0, side * offset}, rng.uniform(-kMaxPlacementHeading, kMaxPlacementHeading)};
}

// Placements are drawn about the x axis; a person may move the line (move_object), so the reward
// and the trial end read it from the world.
constexpr Line kPlacementLine{{0.0, 0.0}, 0.0, true};

// A step's displacement along the line.
double line_progress(const Line& line, const Pose& before, const Pose& after) {
  return dot(after.position - before.position, unit(line.direction));
}

double line_reward(const Line& line, const Pose& before, const Pose& after) {
  const double nearing = std::abs(line_signed_distance(line, before.position)) -
                         std::abs(line_signed_distance(line, after.position));
  return 0.5 * nearing / kForwardSpeed + 0.5 * line_progress(line, before, after) / kForwardSpeed;
}

// Records a step in the trial window; true when the trial ends with it.
bool record_line_step(TrialWindow& window, const Line& line, const Pose& before,
                      const Pose& after) {
  return window.record(line_signed_distance(line, after.position),
                       line_progress(line, before, after));
}

ThingTwo line_robot(const ThingTwoConfig& config, std::uint64_t seed, bool limping) {
  ThingTwo robot(config, seed);
  robot.world().line = kPlacementLine;
  robot.world().trail_capacity = 200;
  if (limping) robot.motors().unplug(LineFollowingTask::kUnpluggedWheel);
  return robot;
}

std::array<double, 3> fetch_state(const ZxReading& zx, const ThingTwoConfig& config) {
  if (!zx.object) return {0.0, 0.0, -1.0};
  return {zx.x / (config.zx_range * std::sin(config.zx_half_fov)), zx.z / config.zx_range, 1.0};
}

double ball_distance(const ThingTwo& robot) {
  return norm(robot.world().ball.position - robot.zx_pose().position);
}

// A ball ahead of the ZX sensor of a robot at `robot`, in its view.
Vec2 draw_ball(Rng& rng, const Pose& robot, const ThingTwoConfig& config) {
  const double distance = rng.uniform(kMinBallDistance, kMaxBallDistance);
  const double bearing = kBallFovShare * config.zx_half_fov * rng.uniform(-1.0, 1.0);
  const Vec2 sensor = robot.position + config.radius * unit(robot.heading);
  return sensor + distance * unit(robot.heading + bearing);
}

std::string_view line_task_name(LineFollowingTask::Variant variant) {
  switch (variant) {
    case LineFollowingTask::Variant::healthy: return "line-following";
    case LineFollowingTask::Variant::limping: return "limping-line-following";
    case LineFollowingTask::Variant::limping_fresh: return "limping-line-following-fresh";
  }
  return "?";
}

PaperRow line_paper_row(LineFollowingTask::Variant variant) {
  switch (variant) {
    case LineFollowingTask::Variant::healthy:
      return {"Table 4: Thing Two", "Line Following", 15.0, 21.0, 398.0};
    case LineFollowingTask::Variant::limping:
      return {"Table 4: Thing Two", "Limping Line Following", 6.0, 20.0, 464.0};
    case LineFollowingTask::Variant::limping_fresh:
      return {"Table 4: Thing Two", "", std::nullopt, std::nullopt, std::nullopt};
  }
  return {};
}

}  // namespace

// --- drive-straight -----------------------------------------------------------------------------

double DriveStraightTask::straightness_reward(const Pose& before, const Pose& after) {
  const Vec2 local = rotate(after.position - before.position, -before.heading);
  const double turn = wrap_angle(after.heading - before.heading);
  const double r = local.x / kForwardSpeed - std::abs(local.y) / kForwardSpeed -
                   std::abs(turn) / kTurnPenaltyScale;
  return std::clamp(r, -1.0, 1.0);
}

DriveStraightTask::DriveStraightTask(const ThingTwoConfig& robot)
    : config_(robot),
      spec_(detail::make_spec("drive-straight", 3, {-1.0, -1.0, -1.0}, {1.0, 1.0, 1.0})),
      robot_(robot, 0) {
  spec_.paper = {"Table 4: Thing Two", "Drive Straight", 13.0, 2.0, 215.0};
  reset(0);
}

void DriveStraightTask::reset(std::uint64_t seed) {
  robot_ = ThingTwo(config_, seed);
  robot_.world().trail_capacity = 200;
  trials_ = 0;
  steps_in_trial_ = 0;
}

std::vector<double> DriveStraightTask::observe() const {
  const auto s = imu_state(robot_.reading());
  return {s.begin(), s.end()};
}

double DriveStraightTask::step(std::span<const double> action) {
  std::array<double, 3> wheels{};
  detail::checked_action(action, spec_, "step", wheels);
  const Pose before = robot_.world().robot;
  robot_.step(wheels);
  const double reward = straightness_reward(before, robot_.world().robot);
  if (++steps_in_trial_ == kTrialSteps) {
    ++trials_;
    steps_in_trial_ = 0;
    robot_.place({});
  }
  return reward;
}

bool DriveStraightTask::solved(const Learner& learner) const {
  const double min_forward =
      kMinStraightProgress * kForwardSpeed * static_cast<double>(kTrialSteps);
  return detail::enough_successes(kStraightEvaluations, kStraightEvaluations, [&](std::size_t i) {
    ThingTwo robot = robot_;
    robot.reseed_noise(kEvaluationSeed + 1 + i);
    robot.place({});
    for (std::size_t t = 0; t < kTrialSteps; ++t) {
      std::array<double, 3> wheels{};
      detail::checked_action(learner.best_action(imu_state(robot.reading())), spec_,
                             "best_action", wheels);
      robot.step(wheels);
    }
    const Pose& end = robot.world().robot;
    return end.position.x >= min_forward &&
           std::abs(end.position.y) <= kMaxStraightSlip * end.position.x &&
           std::abs(end.heading) <= kMaxStraightDrift;
  });
}

// --- line-following and limping-line-following --------------------------------------------------

LineFollowingTask::LineFollowingTask(Variant variant, const ThingTwoConfig& robot)
    : variant_(variant),
      config_(robot),
      spec_(detail::make_spec(std::string(line_task_name(variant)), 1, {-1.0, -1.0, -1.0},
                              {1.0, 1.0, 1.0})),
      robot_(line_robot(robot, 0, variant != Variant::healthy)),
      window_(line_window()) {
  spec_.paper = line_paper_row(variant);
  Rng evaluation(kEvaluationSeed);
  for (Pose& p : evaluation_) p = draw_line_placement(evaluation);
  reset(0);
}

std::unique_ptr<Task> LineFollowingTask::pretraining_task() const {
  if (variant_ != Variant::limping) return nullptr;
  return std::make_unique<LineFollowingTask>(Variant::healthy, config_);
}

void LineFollowingTask::reset(std::uint64_t seed) {
  robot_ = line_robot(config_, seed, variant_ != Variant::healthy);
  rng_.reseed(detail::stream_seed(seed, 1));
  trials_ = 0;
  start_trial();
}

void LineFollowingTask::start_trial() {
  // A placement is drawn about the x axis and put beside the line where it is now.
  const Pose local = draw_line_placement(rng_);
  const Line& line = robot_.world().line;
  place({line.point + rotate(local.position, line.direction), local.heading + line.direction});
}

void LineFollowingTask::place(const Pose& robot) {
  robot_.place(robot);
  window_ = line_window();
}

std::vector<double> LineFollowingTask::observe() const {
  return {static_cast<double>(robot_.reading().line)};
}

double LineFollowingTask::step(std::span<const double> action) {
  std::array<double, 3> wheels{};
  detail::checked_action(action, spec_, "step", wheels);
  const Pose before = robot_.world().robot;
  robot_.step(wheels);
  const Pose& after = robot_.world().robot;
  const Line& line = robot_.world().line;
  const double reward = line_reward(line, before, after);
  if (record_line_step(window_, line, before, after)) {
    ++trials_;
    start_trial();
  }
  return reward;
}

bool LineFollowingTask::solved(const Learner& learner) const {
  return detail::enough_successes(kPlacements, kEvaluationSuccesses, [&](std::size_t i) {
    ThingTwo robot = robot_;
    robot.reseed_noise(kEvaluationSeed + 1 + i);
    robot.world().line = kPlacementLine;  // wherever a person has moved the task's line
    robot.place(evaluation_[i]);
    TrialWindow window = line_window();
    for (int t = 0; t < kLineEvaluationSteps; ++t) {
      const std::array<double, 1> state{static_cast<double>(robot.reading().line)};
      std::array<double, 3> wheels{};
      detail::checked_action(learner.best_action(state), spec_, "best_action", wheels);
      const Pose before = robot.world().robot;
      robot.step(wheels);
      if (record_line_step(window, kPlacementLine, before, robot.world().robot)) return true;
    }
    return false;
  });
}

// --- fetch --------------------------------------------------------------------------------------

FetchTask::FetchTask(const ThingTwoConfig& robot)
    : config_(robot),
      spec_(detail::make_spec("fetch", 3, {-1.0, -1.0, -1.0}, {1.0, 1.0, 1.0})),
      robot_(robot, 0) {
  spec_.paper = {"Table 4: Thing Two", "Fetch", 8.0, 1.0, 246.0};
  Rng evaluation(kEvaluationSeed);
  for (Placement& p : evaluation_) {
    p.robot = {{}, detail::draw_heading(evaluation)};
    p.ball = draw_ball(evaluation, p.robot, config_);
  }
  reset(0);
}

void FetchTask::reset(std::uint64_t seed) {
  robot_ = ThingTwo(config_, seed);
  robot_.world().trail_capacity = 200;
  rng_.reseed(detail::stream_seed(seed, 1));
  trials_ = 0;
  start_trial();
}

void FetchTask::start_trial() {
  const Pose robot{{}, detail::draw_heading(rng_)};
  place(robot, draw_ball(rng_, robot, config_));
}

void FetchTask::place(const Pose& robot, Vec2 ball) {
  robot_.world().ball = {ball, kBallRadius, true};
  robot_.place(robot);
}

double FetchTask::distance() const { return ball_distance(robot_); }

std::vector<double> FetchTask::observe() const {
  const auto s = fetch_state(robot_.reading().zx, config_);
  return {s.begin(), s.end()};
}

double FetchTask::step(std::span<const double> action) {
  std::array<double, 3> wheels{};
  detail::checked_action(action, spec_, "step", wheels);
  const double before = distance();
  robot_.step(wheels);
  const double after = distance();
  if (after <= kFetchReach) {
    ++trials_;
    start_trial();
  }
  return (before - after) / kForwardSpeed;
}

bool FetchTask::solved(const Learner& learner) const {
  return detail::enough_successes(kPlacements, kEvaluationSuccesses, [&](std::size_t i) {
    ThingTwo robot = robot_;
    robot.reseed_noise(kEvaluationSeed + 1 + i);
    robot.world().ball = {evaluation_[i].ball, kBallRadius, true};
    robot.place(evaluation_[i].robot);
    for (int t = 0; t < kFetchEvaluationSteps; ++t) {
      std::array<double, 3> wheels{};
      detail::checked_action(learner.best_action(fetch_state(robot.reading().zx, config_)),
                             spec_, "best_action", wheels);
      robot.step(wheels);
      if (ball_distance(robot) <= kFetchReach) return true;
    }
    return false;
  });
}

}  // namespace fido::sim

namespace fido::sim {

// --- What the training page shows ---------------------------------------------------------------

SceneView DriveStraightTask::scene_view() const {
  return detail::kiwi_view(robot_.world(), robot_.motors(), 500.0, {});
}

bool DriveStraightTask::unplug_motor(std::size_t motor) {
  robot_.motors().unplug(motor);
  return true;
}

SceneView LineFollowingTask::scene_view() const {
  const World& world = robot_.world();
  SceneView view = detail::kiwi_view(world, robot_.motors(), 250.0, {"line"});
  // follow the robot along the line: centre on its foot on the line
  const Vec2 along = unit(world.line.direction);
  view.centre = world.line.point + dot(world.robot.position - world.line.point, along) * along;
  return view;
}

bool LineFollowingTask::move_object(std::string_view object, Vec2 position) {
  if (object != "line") return false;
  detail::require_finite_position(position, spec_.name, "move_object");
  robot_.world().line.point = position;
  return true;
}

bool LineFollowingTask::unplug_motor(std::size_t motor) {
  robot_.motors().unplug(motor);
  return true;
}

SceneView FetchTask::scene_view() const {
  return detail::kiwi_view(robot_.world(), robot_.motors(), 300.0, {"ball"});
}

bool FetchTask::move_object(std::string_view object, Vec2 position) {
  if (object != "ball") return false;
  detail::move_ball(robot_.world(), position, spec_.name);
  return true;
}

bool FetchTask::unplug_motor(std::size_t motor) {
  robot_.motors().unplug(motor);
  return true;
}

}  // namespace fido::sim
