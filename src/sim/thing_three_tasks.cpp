// Thing Three's tasks (the paper's Table 5): draw-square and ping-pong.
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "fido/sim/hardware_tasks.h"
#include "task_support.h"

namespace fido::sim {
namespace {

constexpr std::size_t kPlacements = kEvaluationPlacements;

// draw-square: an 80 px square on the table, centred 170 px in front of the base.
constexpr double kSquareCentre = 170.0;  // px along +x
constexpr double kSquareHalfSide = 40.0;  // px
constexpr double kPenDown = -kPi / 2;    // the hand points straight down

// ping-pong
constexpr double kStanceShoulder = 0.6;  // rad
constexpr double kHomeElbow = -0.8;      // rad: the elbow's centre, and the arm's start
constexpr double kElbowScale = 0.8;      // rad: the state's elbow is (elbow - home) / scale
constexpr double kMinBallElbow = -1.4, kMaxBallElbow = -0.2;  // rad
constexpr double kBallYawSpread = 0.6;   // rad either side of the arm's yaw
constexpr double kMaxBallYaw = 2.5;      // rad: placements stay inside the base's limits
constexpr double kMinBallDistance = 60.0;  // px from the paddle at placement
constexpr double kPongBallRadius = 20.0;   // px
constexpr double kHitDistance = 35.0;      // px: the paddle touches the ball
constexpr double kPongRewardScale = 45.0;  // px: about the paddle's largest step
constexpr int kPongEvaluationSteps = 40;

// --- draw-square helpers ---

std::array<ArmJoints, DrawSquareTask::kWaypoints> square_waypoints(const ThingThreeConfig& c) {
  std::array<ArmJoints, DrawSquareTask::kWaypoints> joints{};
  for (std::size_t i = 0; i < joints.size(); ++i) {
    const auto solution = inverse_kinematics(c, DrawSquareTask::pen_point(i), kPenDown);
    if (!solution) {
      throw std::invalid_argument("draw-square: ThingThreeConfig cannot reach waypoint " +
                                  std::to_string(i));
    }
    joints[i] = *solution;
  }
  return joints;
}

// --- ping-pong helpers ---

std::array<double, 3> pong_state(const ThingThreeReading& r, double max_range) {
  return {r.sonar[0] / max_range, r.sonar[1] / max_range, (r.joints[2] - kHomeElbow) / kElbowScale};
}

double paddle_distance(const ThingThree& robot) {
  return norm(robot.ball().position - robot.points().tool);
}

// A ball hung where the paddle is for a yaw near `arm_yaw` and an elbow in the placements' range,
// at least kMinBallDistance from the paddle of `arm`.
Vec3 draw_pong_ball(Rng& rng, const ThingThreeConfig& config, const ArmJoints& arm) {
  const Vec3 paddle = forward_kinematics(config, arm).tool;
  for (;;) {
    const double yaw = std::clamp(arm[0] + rng.uniform(-kBallYawSpread, kBallYawSpread),
                                  -kMaxBallYaw, kMaxBallYaw);
    const double elbow = rng.uniform(kMinBallElbow, kMaxBallElbow);
    const Vec3 ball = forward_kinematics(config, PingPongTask::stance(yaw, elbow)).tool;
    if (norm(ball - paddle) >= kMinBallDistance) return ball;
  }
}

}  // namespace

// --- draw-square --------------------------------------------------------------------------------

Vec2 DrawSquareTask::corner(std::size_t i) {
  static constexpr std::array<Vec2, kWaypoints> kCorners = {
      Vec2{-1.0, -1.0}, Vec2{1.0, -1.0}, Vec2{1.0, 1.0}, Vec2{-1.0, 1.0}};  // counter-clockwise
  return kCorners.at(i);
}

std::size_t DrawSquareTask::nearest_waypoint(Vec2 point) {
  std::size_t best = 0;
  for (std::size_t i = 1; i < kWaypoints; ++i) {
    if (norm(point - corner(i)) < norm(point - corner(best))) best = i;
  }
  return best;
}

DrawSquareTask::DrawSquareTask(const ThingThreeConfig& robot)
    : config_(robot),
      spec_(detail::make_spec("draw-square", 2, {-1.0, -1.0}, {1.0, 1.0})),
      joints_(square_waypoints(robot)),
      robot_(robot, 0) {
  spec_.paper = {"Table 5: Thing Three", "Draw Square", 5.0, 5.0, 40.0};
  reset(0);
}

void DrawSquareTask::reset(std::uint64_t seed) {
  robot_ = ThingThree(config_, seed);
  rng_.reseed(detail::stream_seed(seed, 1));
  trials_ = 0;
  place(rng_.below(kWaypoints));
}

void DrawSquareTask::place(std::size_t waypoint) {
  robot_.set_joints(joints_.at(waypoint));
  waypoint_ = waypoint;
  correct_in_a_row_ = 0;
  pen_path_[0] = waypoint;
  pen_length_ = 1;
}

std::vector<double> DrawSquareTask::observe() const {
  const Vec2 p = corner(waypoint_);
  return {p.x, p.y};
}

double DrawSquareTask::step(std::span<const double> action) {
  std::array<double, 2> point{};
  detail::checked_action(action, spec_, "step", point);
  const std::size_t next = nearest_waypoint({point[0], point[1]});
  const bool correct = next == (waypoint_ + 1) % kWaypoints;
  robot_.move_to(joints_[next]);
  waypoint_ = next;
  if (pen_length_ == kPenPath) {
    std::copy(pen_path_.begin() + 1, pen_path_.end(), pen_path_.begin());
    --pen_length_;
  }
  pen_path_[pen_length_++] = next;
  correct_in_a_row_ = correct ? correct_in_a_row_ + 1 : 0;
  if (correct_in_a_row_ == kWaypoints) {
    ++trials_;
    correct_in_a_row_ = 0;
  }
  return correct ? 1.0 : -1.0;
}

bool DrawSquareTask::solved(const Learner& learner) const {
  return detail::enough_successes(kWaypoints, kWaypoints, [&](std::size_t i) {
    const Vec2 p = corner(i);
    std::array<double, 2> point{};
    detail::checked_action(learner.best_action({p.x, p.y}), spec_, "best_action", point);
    return nearest_waypoint({point[0], point[1]}) == (i + 1) % kWaypoints;
  });
}

// --- ping-pong ----------------------------------------------------------------------------------

ArmJoints PingPongTask::stance(double yaw, double elbow) {
  return {yaw, kStanceShoulder, elbow, 0.0, 0.0};
}

PingPongTask::PingPongTask(const ThingThreeConfig& robot)
    : config_(robot),
      spec_(detail::make_spec("ping-pong", 3, {-1.0, -1.0}, {1.0, 1.0})),
      robot_(robot, 0) {
  spec_.paper = {"Table 5: Thing Three", "Ping Pong", 8.0, 3.0, 379.0};
  Rng evaluation(kEvaluationSeed);
  for (Placement& p : evaluation_) {
    p = {0.0, kHomeElbow, draw_pong_ball(evaluation, config_, stance(0.0, kHomeElbow))};
  }
  reset(0);
}

void PingPongTask::reset(std::uint64_t seed) {
  robot_ = ThingThree(config_, seed);
  rng_.reseed(detail::stream_seed(seed, 1));
  trials_ = 0;
  robot_.set_joints(stance(0.0, kHomeElbow));
  start_trial();
}

void PingPongTask::start_trial() {
  const ArmJoints arm = robot_.joints();
  place(arm[0], arm[2], draw_pong_ball(rng_, config_, arm));
}

void PingPongTask::place(double yaw, double elbow, Vec3 ball) {
  robot_.ball() = {ball, kPongBallRadius, true};
  robot_.set_joints(stance(yaw, elbow));
}

double PingPongTask::distance() const { return paddle_distance(robot_); }

std::vector<double> PingPongTask::observe() const {
  const auto s = pong_state(robot_.reading(), config_.sonar_max_range);
  return {s.begin(), s.end()};
}

double PingPongTask::step(std::span<const double> action) {
  std::array<double, 2> a{};
  detail::checked_action(action, spec_, "step", a);
  const double before = distance();
  robot_.step(std::array<double, kArmJoints>{a[0], 0.0, a[1], 0.0, 0.0});
  const double after = distance();
  if (after <= kHitDistance) {
    ++trials_;
    start_trial();
  }
  return (before - after) / kPongRewardScale;
}

bool PingPongTask::solved(const Learner& learner) const {
  return detail::enough_successes(kPlacements, kEvaluationSuccesses, [&](std::size_t i) {
    const Placement& p = evaluation_[i];
    ThingThree robot = robot_;
    robot.reseed_noise(kEvaluationSeed + 1 + i);
    robot.ball() = {p.ball, kPongBallRadius, true};
    robot.set_joints(stance(p.yaw, p.elbow));
    for (int t = 0; t < kPongEvaluationSteps; ++t) {
      std::array<double, 2> a{};
      detail::checked_action(
          learner.best_action(pong_state(robot.reading(), config_.sonar_max_range)), spec_,
          "best_action", a);
      robot.step(std::array<double, kArmJoints>{a[0], 0.0, a[1], 0.0, 0.0});
      if (paddle_distance(robot) <= kHitDistance) return true;
    }
    return false;
  });
}

// --- What the training page shows ---------------------------------------------------------------

namespace {

// The arm seen from above: the base at the centre, out a little past the arm's reach.
SceneView arm_view(const ThingThreeConfig& config, std::vector<std::string> draggable) {
  SceneView view;
  view.centre = {0.0, 0.0};
  view.radius = config.upper_arm + config.forearm + config.hand + 40.0;
  view.draggable = std::move(draggable);
  return view;
}

}  // namespace

Vec3 DrawSquareTask::pen_point(std::size_t waypoint) {
  const Vec2 p = corner(waypoint);
  return {kSquareCentre + kSquareHalfSide * p.x, kSquareHalfSide * p.y, 0.0};
}

bool DrawSquareTask::arm_scene(ArmScene& scene) const {
  describe_arm(robot_, scene);
  scene.waypoints.clear();
  for (std::size_t i = 0; i < kWaypoints; ++i) scene.waypoints.push_back(pen_point(i));
  scene.waypoint = waypoint_;
  scene.pen.clear();
  for (std::size_t i = 0; i < pen_length_; ++i) scene.pen.push_back(pen_point(pen_path_[i]));
  return true;
}

SceneView DrawSquareTask::scene_view() const { return arm_view(config_, {}); }

bool PingPongTask::arm_scene(ArmScene& scene) const {
  describe_arm(robot_, scene);
  scene.waypoints.clear();
  scene.waypoint.reset();
  scene.pen.clear();
  return true;
}

SceneView PingPongTask::scene_view() const { return arm_view(config_, {"ball"}); }

Vec3 PingPongTask::reachable_ball(Vec2 position) const {
  detail::require_finite_position(position, spec_.name, "move_object");
  const double yaw = std::clamp(std::atan2(position.y, position.x), -kMaxBallYaw, kMaxBallYaw);
  const double reach = std::hypot(position.x, position.y);
  // The stance's tool moves away from the base as the elbow straightens; a fine scan of the
  // placements' elbow range finds the one whose reach is nearest.
  constexpr int kScan = 240;
  Vec3 best{};
  double best_error = std::numeric_limits<double>::infinity();
  for (int i = 0; i <= kScan; ++i) {
    const double elbow = kMinBallElbow + (kMaxBallElbow - kMinBallElbow) * i / kScan;
    const Vec3 tool = forward_kinematics(config_, stance(yaw, elbow)).tool;
    const double error = std::abs(std::hypot(tool.x, tool.y) - reach);
    if (error < best_error) {
      best_error = error;
      best = tool;
    }
  }
  return best;
}

bool PingPongTask::move_object(std::string_view object, Vec2 position) {
  if (object != "ball") return false;
  robot_.place_ball({reachable_ball(position), kPongBallRadius, true});
  return true;
}

}  // namespace fido::sim
