// The paper's eight hardware tasks (§5.2, Tables 3-5) on the simulated robots of thing_one.h,
// thing_two.h and thing_three.h, as concrete Tasks (task.h). docs/hardware-tasks.md defines each
// one's state, action, reward, trial end and solved predicate, and says where it differs from the
// paper. make_task() returns these; code that only runs the benchmark needs only task.h.
//
// Each run has its own robot: reset(seed) builds it from `seed` (its motor gains and its sensor
// noise), and draws its placements from a separate stream of the same seed. A solved predicate
// replays fixed evaluation placements, drawn once at construction from kEvaluationSeed, on a copy
// of the run's robot (the robot the learner learned) whose noise restarts from a seed of its own
// for each placement; it changes neither the learner nor the task.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <span>
#include <vector>

#include "fido/learner.h"
#include "fido/rng.h"
#include "fido/sim/arm_scene.h"
#include "fido/sim/benchmark_tasks.h"
#include "fido/sim/geometry.h"
#include "fido/sim/task.h"
#include "fido/sim/thing_one.h"
#include "fido/sim/thing_three.h"
#include "fido/sim/thing_two.h"
#include "fido/sim/trial_window.h"

namespace fido::sim {

// The names, in the order of the paper's tables; "limping-line-following-fresh" is the control
// row beside "limping-line-following": a fresh learner on the same limping robot.
std::vector<std::string> hardware_task_names();

// stay-still (Thing One): state [light, yaw rate / 0.6, forward acceleration / 30, microphone];
// action [left, right] in [-1,1]²; reward 1 - 2·min(1, m / 0.5), m = how far the wheels moved
// this step as a fraction of full speed. Trials of 20 steps, each with new ambient light and
// sound. Solved when from 10 evaluation starts the greedy robot moves at most 20 px in 20 steps
// in every one.
class StayStillTask final : public Task {
 public:
  static constexpr std::size_t kTrialSteps = 20;
  explicit StayStillTask(const ThingOneConfig& robot = {});
  const TaskSpec& spec() const override { return spec_; }
  void reset(std::uint64_t seed) override;
  std::vector<double> observe() const override;
  double step(std::span<const double> action) override;
  bool solved(const Learner& learner) const override;
  std::uint64_t trials_completed() const override { return trials_; }

  const ThingOne& robot() const { return robot_; }
  const World* scene() const override { return &robot_.world(); }
  SceneView scene_view() const override;
  bool unplug_motor(std::size_t motor) override;
  // The wheels' travel over the last step as a fraction of full speed: the centre's displacement
  // plus half the wheelbase times the turn, over max_speed.
  static double motion(const ThingOne& robot, const Pose& before);

  struct Placement {
    double light = 0.0, sound = 0.0;
  };

 private:
  void start_trial();

  ThingOneConfig config_;
  TaskSpec spec_;
  ThingOne robot_;
  Rng rng_;
  std::size_t steps_in_trial_ = 0;
  std::uint64_t trials_ = 0;
  std::array<Placement, kEvaluationPlacements> evaluation_{};
};

// drive-to-point (Thing One): state [cos φ, sin φ], the target's bearing in the robot's frame;
// action [left, right] in [-1,1]²; actions_per_reward = 4, each rewarded (d_before - d_after)/30
// (only the 4th is given to the learner). The target is placed within 750 px (0.75 m) of the
// robot; a trial ends at d <= 100 px (10 cm). Solved when from 10 evaluation placements the
// greedy robot reaches d <= 100 within 80 actions in >= 9.
class DriveToPointTask final : public Task {
 public:
  explicit DriveToPointTask(const ThingOneConfig& robot = {});
  const TaskSpec& spec() const override { return spec_; }
  void reset(std::uint64_t seed) override;
  std::vector<double> observe() const override;
  double step(std::span<const double> action) override;
  bool solved(const Learner& learner) const override;
  std::uint64_t trials_completed() const override { return trials_; }

  const ThingOne& robot() const { return robot_; }
  const World* scene() const override { return &robot_.world(); }
  SceneView scene_view() const override;
  // "target" (or "beacon"): the point to drive to, mid-trial.
  bool move_object(std::string_view object, Vec2 position) override;
  bool unplug_motor(std::size_t motor) override;
  // Starts a trial with the robot and the target placed by hand.
  void place(const Pose& robot, Vec2 target);
  double distance() const;

  struct Placement {
    Pose robot;
    Vec2 target;
  };

 private:
  void start_trial();

  ThingOneConfig config_;
  TaskSpec spec_;
  ThingOne robot_;
  Rng rng_;
  std::uint64_t trials_ = 0;
  std::array<Placement, kEvaluationPlacements> evaluation_{};
};

// drive-straight (Thing Two): state [yaw rate / 0.5, forward acceleration / 30, sideways
// acceleration / 30] from the IMU; action the three wheel commands in [-1,1]³; reward
// clamp(f/F - |l|/F - |ω|/0.05, -1, 1) for the step's forward f and sideways l displacement (px,
// frame of the step's start) and turn ω (rad), F = 34.64 px (full forward speed). Trials of 20
// steps from rest. Solved when in each of 3 evaluation trials (their own sensor noise) the greedy
// robot ends >= 346 px ahead of its start line, at most 15 % of that to either side, and turned
// by at most 0.2 rad.
class DriveStraightTask final : public Task {
 public:
  static constexpr std::size_t kTrialSteps = 20;
  explicit DriveStraightTask(const ThingTwoConfig& robot = {});
  const TaskSpec& spec() const override { return spec_; }
  void reset(std::uint64_t seed) override;
  std::vector<double> observe() const override;
  double step(std::span<const double> action) override;
  bool solved(const Learner& learner) const override;
  std::uint64_t trials_completed() const override { return trials_; }

  const ThingTwo& robot() const { return robot_; }
  ThingTwo& robot() { return robot_; }
  const World* scene() const override { return &robot_.world(); }
  SceneView scene_view() const override;
  bool unplug_motor(std::size_t motor) override;
  // The reward of a step from `before` to the robot's pose now.
  static double straightness_reward(const Pose& before, const Pose& after);

 private:
  ThingTwoConfig config_;
  TaskSpec spec_;
  ThingTwo robot_;
  std::size_t steps_in_trial_ = 0;
  std::uint64_t trials_ = 0;
};

// line-following, limping-line-following and limping-line-following-fresh (Thing Two): the line
// is the x axis, direction +x. State [line sensor], -1 / 0 / +1; action the three wheel commands
// in [-1,1]³; reward 0.5·(|s_before| - |s_after|)/F + 0.5·(progress along +x)/F, F = 34.64 px. A
// placement puts the robot at a signed offset drawn from ±[20, 60] px with a heading drawn from
// [-0.3, 0.3] rad; a trial ends when |s| <= 20 px after each of the last 10 steps with a mean
// progress >= 10 px/step. Solved when from 10 evaluation placements the trial ends within 60 steps
// in >= 9. The limping variants unplug wheel 1 (Motors::unplug) when the run starts; the
// pretrained one's pretraining_task() is line-following on the same robot.
class LineFollowingTask final : public Task {
 public:
  enum class Variant { healthy, limping, limping_fresh };
  // The wheel the limping variants unplug: wheel 1, rear left (kKiwiWheelAngles[1] = 120°).
  static constexpr std::size_t kUnpluggedWheel = 1;

  explicit LineFollowingTask(Variant variant, const ThingTwoConfig& robot = {});
  const TaskSpec& spec() const override { return spec_; }
  void reset(std::uint64_t seed) override;
  std::vector<double> observe() const override;
  double step(std::span<const double> action) override;
  bool solved(const Learner& learner) const override;
  std::uint64_t trials_completed() const override { return trials_; }
  std::unique_ptr<Task> pretraining_task() const override;

  Variant variant() const { return variant_; }
  const ThingTwo& robot() const { return robot_; }
  const World* scene() const override { return &robot_.world(); }
  SceneView scene_view() const override;
  // "line": moves the line, mid-trial, to pass through `position` (its direction kept); the
  // reward and the trial end follow it. Placements and the solved predicate keep the x axis.
  bool move_object(std::string_view object, Vec2 position) override;
  bool unplug_motor(std::size_t motor) override;
  // Starts a trial with the robot placed by hand (the window starts empty).
  void place(const Pose& robot);


 private:
  void start_trial();

  Variant variant_;
  ThingTwoConfig config_;
  TaskSpec spec_;
  ThingTwo robot_;
  Rng rng_;
  TrialWindow window_;
  std::uint64_t trials_ = 0;
  std::array<Pose, kEvaluationPlacements> evaluation_{};
};

// fetch (Thing Two): a ball (radius 20 px) lies in front of the robot, in the ZX sensor's view.
// State [x / 135.5, z / 240, 1] while the ZX sensor sees it, [0, 0, -1] when it reports no
// object; action the three wheel commands in [-1,1]³; reward (d_before - d_after)/F, d the
// distance from the ZX sensor to the ball, F = 34.64 px. A placement puts the ball 80-220 px ahead
// of the sensor within 0.8 of its half field of view; a trial ends at d <= 40 px (the ball at the
// robot's front). Solved when from 10 evaluation placements the greedy robot reaches it within 30
// steps in >= 9.
class FetchTask final : public Task {
 public:
  explicit FetchTask(const ThingTwoConfig& robot = {});
  const TaskSpec& spec() const override { return spec_; }
  void reset(std::uint64_t seed) override;
  std::vector<double> observe() const override;
  double step(std::span<const double> action) override;
  bool solved(const Learner& learner) const override;
  std::uint64_t trials_completed() const override { return trials_; }

  const ThingTwo& robot() const { return robot_; }
  const World* scene() const override { return &robot_.world(); }
  SceneView scene_view() const override;
  // "ball": where the ball lies, mid-trial.
  bool move_object(std::string_view object, Vec2 position) override;
  bool unplug_motor(std::size_t motor) override;
  // Starts a trial with the robot and the ball placed by hand.
  void place(const Pose& robot, Vec2 ball);
  double distance() const;

  struct Placement {
    Pose robot;
    Vec2 ball;
  };

 private:
  void start_trial();

  ThingTwoConfig config_;
  TaskSpec spec_;
  ThingTwo robot_;
  Rng rng_;
  std::uint64_t trials_ = 0;
  std::array<Placement, kEvaluationPlacements> evaluation_{};
};

// draw-square (Thing Three): four waypoints, the corners of an 80 px square on the table, each a
// set of joint angles (inverse_kinematics with the pen pointing down). State: the current
// waypoint's pen position in the square's frame, (±1, ±1). Action [x, y] in [-1,1]²: a point in
// that frame; the arm moves to the waypoint nearest to it. Reward +1 for the next edge of the
// square (counter-clockwise seen from above), -1 for any other move (a wrong edge, a diagonal or
// staying put); four correct edges in a row complete a trial. Solved when from each of the four
// corners the greedy policy draws the next edge.
class DrawSquareTask final : public Task {
 public:
  static constexpr std::size_t kWaypoints = 4;
  explicit DrawSquareTask(const ThingThreeConfig& robot = {});
  const TaskSpec& spec() const override { return spec_; }
  void reset(std::uint64_t seed) override;
  std::vector<double> observe() const override;
  double step(std::span<const double> action) override;
  bool solved(const Learner& learner) const override;
  std::uint64_t trials_completed() const override { return trials_; }

  const ThingThree& robot() const { return robot_; }
  std::size_t waypoint() const { return waypoint_; }
  // Waypoint i's joints and its pen position in the square's frame.
  const ArmJoints& waypoint_joints(std::size_t i) const { return joints_.at(i); }
  static Vec2 corner(std::size_t i);
  // Waypoint i's pen position on the table (px, world frame).
  static Vec3 pen_point(std::size_t i);
  // The waypoint nearest to an action (a point in the square's frame).
  static std::size_t nearest_waypoint(Vec2 point);
  // Moves the arm to waypoint i by hand, outside any trial.
  void place(std::size_t waypoint);

  // The arm, the square's corners and the pen's last kPenPath waypoints (the current one last).
  static constexpr std::size_t kPenPath = 9;
  bool arm_scene(ArmScene& scene) const override;
  SceneView scene_view() const override;

 private:
  ThingThreeConfig config_;
  TaskSpec spec_;
  std::array<ArmJoints, kWaypoints> joints_{};
  ThingThree robot_;
  Rng rng_;
  std::size_t waypoint_ = 0;
  std::array<std::size_t, kPenPath> pen_path_{};  // oldest first
  std::size_t pen_length_ = 0;
  std::size_t correct_in_a_row_ = 0;
  std::uint64_t trials_ = 0;
};

// ping-pong (Thing Three): a ball (radius 20 px) hangs where the paddle can reach it. The arm
// holds its shoulder at 0.6 rad and its wrist and paddle at 0; the action [yaw, elbow] in [-1,1]²
// is those two joints' velocity commands. State [left sonar, right sonar] / 500 px and the elbow's
// position, (elbow + 0.8) / 0.8. Reward (d_before - d_after)/45 for the paddle-ball distance d; a
// trial ends with a hit, d <= 35 px. A placement hangs the ball at the paddle's position for a
// yaw within ±0.6 rad of the arm's and an elbow in [-1.4, -0.2], at least 60 px from the paddle.
// Solved when from 10 evaluation placements (the arm at yaw 0, elbow -0.8) the greedy arm hits
// the ball within 40 steps in >= 9.
class PingPongTask final : public Task {
 public:
  explicit PingPongTask(const ThingThreeConfig& robot = {});
  const TaskSpec& spec() const override { return spec_; }
  void reset(std::uint64_t seed) override;
  std::vector<double> observe() const override;
  double step(std::span<const double> action) override;
  bool solved(const Learner& learner) const override;
  std::uint64_t trials_completed() const override { return trials_; }

  const ThingThree& robot() const { return robot_; }
  // The stance's joints for a yaw and an elbow angle.
  static ArmJoints stance(double yaw, double elbow);
  // Starts a trial with the arm and the ball placed by hand.
  void place(double yaw, double elbow, Vec3 ball);
  double distance() const;

  bool arm_scene(ArmScene& scene) const override;
  // Seen from above, with the ball to drag.
  SceneView scene_view() const override;
  // "ball": hangs the ball, mid-trial, where a placement could have hung it nearest to `position`
  // seen from above (its yaw within the base's reach, the stance's elbow in [-1.4, -0.2]), so
  // that the paddle can always reach it.
  bool move_object(std::string_view object, Vec2 position) override;
  // Where move_object would hang the ball for `position`.
  Vec3 reachable_ball(Vec2 position) const;

  struct Placement {
    double yaw = 0.0, elbow = 0.0;
    Vec3 ball;
  };

 private:
  void start_trial();

  ThingThreeConfig config_;
  TaskSpec spec_;
  ThingThree robot_;
  Rng rng_;
  std::uint64_t trials_ = 0;
  std::array<Placement, kEvaluationPlacements> evaluation_{};
};

}  // namespace fido::sim
