// The eight hardware tasks of docs/hardware-tasks.md: names and specs, rewards against
// hand-computed values, and each solved predicate against a scripted perfect policy (one that
// knows the robot, as a good programmer of it would) and a useless one.
#include "fido/sim/hardware_tasks.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <string>
#include <vector>

#include "fido/sim/kinematics.h"
#include "support/scripted_learner.h"

namespace fido::sim {
namespace {

using Scripted = fido::testing::ScriptedLearner;

Scripted constant(std::vector<double> action) {
  return Scripted([action](std::span<const double>) { return action; });
}

// Wheel commands that give Thing Two `twist` despite its gains (a calibrated program), scaled
// down together when one would exceed 1.
std::vector<double> kiwi_commands(const ThingTwo& robot, const Twist& twist) {
  const auto u = kiwi_inverse(twist, robot.config().radius);
  std::vector<double> c(3);
  double largest = 1.0;
  for (std::size_t i = 0; i < 3; ++i) {
    const double gain = robot.motors().plugged(i) ? robot.motors().gain(i) : 1.0;
    c[i] = robot.motors().plugged(i) ? u[i] / (robot.config().max_speed * gain) : 0.0;
    largest = std::max(largest, std::abs(c[i]));
  }
  for (double& x : c) x /= largest;
  return c;
}

// Steers a differential drive toward heading error `error`: spins in place when far off,
// otherwise drives forward turning toward it.
std::vector<double> steer(double error) {
  const double t = std::clamp(error / 0.6, -1.0, 1.0);
  if (std::abs(error) > 0.5) return {-t, t};
  const double f = 1.0 - std::abs(t);
  return {f - t, f + t};
}

// --- names, specs, suites -----------------------------------------------------------------------

TEST(HardwareTasks, NamesSpecsAndPaperRows) {
  const std::vector<std::string> names = {"stay-still",     "drive-to-point",
                                          "drive-straight", "line-following",
                                          "fetch",          "limping-line-following",
                                          "limping-line-following-fresh",
                                          "draw-square",    "ping-pong"};
  EXPECT_EQ(hardware_task_names(), names);
  const std::vector<std::size_t> dims = {4, 2, 3, 1, 3, 1, 1, 2, 3};
  const std::vector<std::size_t> actions = {2, 2, 3, 3, 3, 3, 3, 2, 2};
  const std::vector<std::string> tables = {"Table 3: Thing One",  "Table 3: Thing One",
                                           "Table 4: Thing Two",  "Table 4: Thing Two",
                                           "Table 4: Thing Two",  "Table 4: Thing Two",
                                           "Table 4: Thing Two",  "Table 5: Thing Three",
                                           "Table 5: Thing Three"};
  const std::vector<double> paper = {3, 18, 13, 15, 8, 6, -1, 5, 8};
  for (std::size_t i = 0; i < names.size(); ++i) {
    const auto task = make_task(names[i]);
    const TaskSpec& spec = task->spec();
    EXPECT_EQ(spec.name, names[i]);
    EXPECT_EQ(spec.state_dims, dims[i]) << names[i];
    EXPECT_EQ(task->observe().size(), dims[i]) << names[i];
    EXPECT_EQ(spec.action_min, std::vector<double>(actions[i], -1.0)) << names[i];
    EXPECT_EQ(spec.action_max, std::vector<double>(actions[i], 1.0)) << names[i];
    EXPECT_EQ(spec.actions_per_reward, names[i] == "drive-to-point" ? 4u : 1u) << names[i];
    EXPECT_EQ(spec.paper.table, tables[i]) << names[i];
    EXPECT_EQ(spec.paper.iterations.value_or(-1.0), paper[i]) << names[i];
  }
  const auto suites = task_suites();
  ASSERT_EQ(suites.size(), 2u);
  EXPECT_EQ(suites[0].name, "simulated");
  EXPECT_EQ(suites[1].name, "hardware");
  EXPECT_EQ(suites[1].tasks, names);
  EXPECT_EQ(task_names().size(), 5u + names.size());
  for (const auto& name : task_names()) EXPECT_EQ(make_task(name)->spec().name, name);
}

TEST(HardwareTasks, OnlyTheLimpingTaskStartsFromATrainedLearner) {
  for (const auto& name : task_names()) {
    const auto first = make_task(name)->pretraining_task();
    if (name == "limping-line-following") {
      ASSERT_NE(first, nullptr);
      EXPECT_EQ(first->spec().name, "line-following");
    } else {
      EXPECT_EQ(first, nullptr) << name;
    }
  }
}

// --- stay-still ---------------------------------------------------------------------------------

TEST(StayStill, RewardsStillnessAndPunishesMotion) {
  StayStillTask task;
  task.reset(1);
  EXPECT_EQ(task.step(std::vector<double>{0.0, 0.0}), 1.0);
  EXPECT_EQ(task.step(std::vector<double>{0.05, -0.05}), 1.0);  // inside the dead band
  double reward = 0.0;
  for (int i = 0; i < 3; ++i) reward = task.step(std::vector<double>{1.0, 1.0});
  EXPECT_EQ(reward, -1.0);  // full speed: motion about 1, beyond the 0.5 that earns -1
  // Motion 0.25 of full speed (both wheels at 0.25 with gains 1, after the lag) earns 0.
  StayStillTask ideal(ThingOneConfig{30.0, 100.0, MotorImperfections::none()});
  ideal.reset(1);
  EXPECT_NEAR(ideal.step(std::vector<double>{0.25, 0.25}), 0.0, 1e-12);
  EXPECT_NEAR(ideal.step(std::vector<double>{-0.1, 0.1}), 1.0 - 2.0 * (0.1 / 0.5), 1e-12);
}

TEST(StayStill, PredicateWantsTheWheelsInsideTheDeadBand) {
  StayStillTask task;
  task.reset(3);
  EXPECT_TRUE(task.solved(constant({0.0, 0.0})));
  EXPECT_TRUE(task.solved(constant({0.07, -0.07})));
  EXPECT_FALSE(task.solved(constant({0.2, 0.2})));
  EXPECT_FALSE(task.solved(constant({1.0, -1.0})));
  // Still in the dark only: moving when the light is bright fails too.
  EXPECT_FALSE(task.solved(Scripted([](std::span<const double> s) {
    return std::vector<double>{s[0] > 0.5 ? 0.5 : 0.0, 0.0};
  })));
}

// --- drive-to-point -----------------------------------------------------------------------------

TEST(DriveToPoint, RewardIsProgressOverThirtyAndTrialsEndAtTenCentimetres) {
  DriveToPointTask task(ThingOneConfig{30.0, 100.0, MotorImperfections::none()});
  task.reset(1);
  task.place({}, {500.0, 0.0});
  EXPECT_NEAR(task.step(std::vector<double>{1.0, 1.0}), 1.0, 1e-12);
  EXPECT_NEAR(task.distance(), 470.0, 1e-9);
  EXPECT_NEAR(task.step(std::vector<double>{-0.5, -0.5}), -0.5, 1e-12);
  task.place({}, {125.0, 0.0});
  EXPECT_EQ(task.trials_completed(), 0u);
  task.step(std::vector<double>{1.0, 1.0});  // 95 px away: the trial ends, a new one starts
  EXPECT_EQ(task.trials_completed(), 1u);
  EXPECT_GT(task.distance(), 100.0);
}

TEST(DriveToPoint, PerfectPolicySolvesAndUselessOnesDoNot) {
  const Scripted perfect([](std::span<const double> s) { return steer(std::atan2(s[1], s[0])); });
  DriveToPointTask task;
  for (std::uint64_t seed : {0u, 1u, 77u}) {
    task.reset(seed);
    EXPECT_TRUE(task.solved(perfect)) << seed;
  }
  EXPECT_FALSE(task.solved(constant({0.0, 0.0})));
  EXPECT_FALSE(task.solved(constant({1.0, 1.0})));
}

// --- drive-straight -----------------------------------------------------------------------------

TEST(DriveStraight, RewardWeighsProgressAgainstSlipAndTurn) {
  EXPECT_NEAR(DriveStraightTask::straightness_reward({}, {{34.64101615137754, 0.0}, 0.0}), 1.0,
              1e-12);
  // Half speed with 5 px of slip: (17.32 - 5) / 34.64 = 0.3557; a turn of 0.01 costs 0.2 more.
  EXPECT_NEAR(DriveStraightTask::straightness_reward({}, {{17.32050807568877, 5.0}, 0.0}),
              (17.32050807568877 - 5.0) / 34.64101615137754, 1e-12);
  EXPECT_NEAR(DriveStraightTask::straightness_reward({}, {{17.32050807568877, -5.0}, 0.01}),
              (17.32050807568877 - 5.0) / 34.64101615137754 - 0.2, 1e-12);
  // In the frame of the step's start: facing +y, moving +y is forward.
  const Pose facing_y{{}, kPi / 2};
  EXPECT_NEAR(
      DriveStraightTask::straightness_reward(facing_y, {{0.0, 34.64101615137754}, kPi / 2}), 1.0,
      1e-12);
  EXPECT_EQ(DriveStraightTask::straightness_reward({}, {{}, 0.5}), -1.0);  // spinning
}

TEST(DriveStraight, OnlyACalibratedRatioSolvesIt) {
  DriveStraightTask task;
  for (std::uint64_t seed : {0u, 1u, 77u}) {
    task.reset(seed);
    const ThingTwo& robot = task.robot();
    const Scripted perfect([&robot](std::span<const double>) {
      return kiwi_commands(robot, {30.0, 0.0, 0.0});
    });
    EXPECT_TRUE(task.solved(perfect)) << seed;
  }
  // The nominal ratio drifts on a robot whose gains differ by 10 %.
  task.reset(0);
  task.robot().motors().set_gains(std::vector<double>{1.0, 0.95, 1.05});
  EXPECT_FALSE(task.solved(constant({0.0, -1.0, 1.0})));
  EXPECT_FALSE(task.solved(constant({0.0, 0.0, 0.0})));
  EXPECT_FALSE(task.solved(constant({1.0, 1.0, 1.0})));
  EXPECT_FALSE(task.solved(constant({1.0, -0.5, -0.5})));  // straight, but sideways
}

// --- line-following -----------------------------------------------------------------------------

// Healthy: drive forward and strafe toward the line.
Scripted line_perfect(const LineFollowingTask& task) {
  return Scripted([&task](std::span<const double> s) {
    return kiwi_commands(task.robot(), {20.0, 10.0 * s[0], 0.0});
  });
}

TEST(LineFollowing, RewardIsNearingAndProgress) {
  LineFollowingTask task(LineFollowingTask::Variant::healthy,
                         ThingTwoConfig{30.0, 60.0, MotorImperfections::none()});
  task.reset(1);
  task.place({{0.0, 50.0}, 0.0});
  EXPECT_EQ(task.observe()[0], -1.0);  // left of the line
  // Straight ahead at full speed: no nearing, 34.64 px of progress: reward 0.5.
  EXPECT_NEAR(task.step(std::vector<double>{0.0, -1.0, 1.0}), 0.5, 1e-9);
  // A strafe right by 30 px (command (-1, 0.5, 0.5)): nearing 30, no progress.
  EXPECT_NEAR(task.step(std::vector<double>{-1.0, 0.5, 0.5}), 0.5 * 30.0 / 34.64101615137754,
              1e-9);
  EXPECT_EQ(task.observe()[0], -1.0);  // y = 20 still reads left
}

TEST(LineFollowing, PerfectPolicySolvesAndUselessOnesDoNot) {
  LineFollowingTask task(LineFollowingTask::Variant::healthy);
  for (std::uint64_t seed : {0u, 1u, 77u}) {
    task.reset(seed);
    EXPECT_TRUE(task.solved(line_perfect(task))) << seed;
    double total = 0.0;
    const Scripted p = line_perfect(task);
    for (int i = 0; i < 300; ++i) total += task.step(p.best_action(task.observe()));
    EXPECT_GE(task.trials_completed(), 5u) << seed;
    EXPECT_GT(total, 0.0);
  }
  EXPECT_FALSE(task.solved(constant({0.0, 0.0, 0.0})));
  EXPECT_FALSE(task.solved(constant({0.0, -1.0, 1.0})));  // ahead, never toward the line
  // Away from the line: strafing the wrong way.
  EXPECT_FALSE(task.solved(Scripted([&task](std::span<const double> s) {
    return kiwi_commands(task.robot(), {20.0, -10.0 * s[0], 0.0});
  })));
}

// --- limping-line-following ---------------------------------------------------------------------

// With wheel 1 (rear left) unplugged, the robot can only slide along the line from that wheel
// to its centre (body direction -60°) and turn about that wheel: it drives like a car whose rear
// axle is the dead wheel, at 60° to its heading. This policy slides and steers with that.
Scripted limping_perfect(const LineFollowingTask& task) {
  return Scripted([&task](std::span<const double> s) {
    const double speed = s[0] == 0.0 ? 30.0 : 20.0;
    const double turn = 0.2 * s[0];  // left of the line (-1): turn right
    // The centre's velocity: `speed` along (1/2, -√3/2), plus turn × (centre - wheel 1), with the
    // centre 60 px from the wheel at (30, -52) relative to it.
    const double f = 0.5 * speed + 30.0 * std::sqrt(3.0) * turn;
    const double l = -0.5 * std::sqrt(3.0) * speed + 30.0 * turn;
    return kiwi_commands(task.robot(), {f, l, turn});
  });
}

TEST(LimpingLineFollowing, WheelOneIsUnpluggedOnTheSameRobot) {
  LineFollowingTask healthy(LineFollowingTask::Variant::healthy);
  LineFollowingTask limping(LineFollowingTask::Variant::limping);
  LineFollowingTask fresh(LineFollowingTask::Variant::limping_fresh);
  for (std::uint64_t seed : {4u, 9u}) {
    healthy.reset(seed);
    limping.reset(seed);
    fresh.reset(seed);
    EXPECT_TRUE(healthy.robot().motors().plugged(1));
    EXPECT_FALSE(limping.robot().motors().plugged(1));
    EXPECT_FALSE(fresh.robot().motors().plugged(1));
    EXPECT_TRUE(limping.robot().motors().plugged(0));
    for (std::size_t i = 0; i < 3; ++i) {
      EXPECT_EQ(limping.robot().motors().gain(i), healthy.robot().motors().gain(i));
    }
    EXPECT_EQ(limping.robot().world().robot, healthy.robot().world().robot);
  }
  // The healthy policy spins the limping robot about its dead wheel: it fails there.
  limping.reset(4);
  healthy.reset(4);
  EXPECT_TRUE(healthy.solved(line_perfect(healthy)));
  EXPECT_FALSE(limping.solved(line_perfect(limping)));
}

TEST(LimpingLineFollowing, PerfectPolicySolvesAndUselessOnesDoNot) {
  for (auto variant :
       {LineFollowingTask::Variant::limping, LineFollowingTask::Variant::limping_fresh}) {
    LineFollowingTask task(variant);
    for (std::uint64_t seed : {0u, 1u, 77u}) {
      task.reset(seed);
      EXPECT_TRUE(task.solved(limping_perfect(task))) << seed;
    }
    EXPECT_FALSE(task.solved(constant({0.0, 0.0, 0.0})));
    EXPECT_FALSE(task.solved(constant({-1.0, 0.0, 1.0})));  // sliding, never steering
  }
}

// --- fetch --------------------------------------------------------------------------------------

// Translates the ZX sensor straight at the ball, as fast as the robot allows; turns in place when
// it sees nothing.
Scripted fetch_perfect(const FetchTask& task) {
  return Scripted([&task](std::span<const double> s) {
    const ThingTwoConfig& c = task.robot().config();
    if (s[2] < 0.0) return kiwi_commands(task.robot(), {0.0, 0.0, 0.3});
    const Vec2 ball{s[1] * c.zx_range, s[0] * c.zx_range * std::sin(c.zx_half_fov)};
    const double d = norm(ball);
    const double speed = std::min(30.0, d);
    return kiwi_commands(task.robot(), {speed * ball.x / d, speed * ball.y / d, 0.0});
  });
}

TEST(Fetch, StateAndReward) {
  FetchTask task(ThingTwoConfig{30.0, 60.0, MotorImperfections::none(), 10.0, 0.0, 240.0, 0.6,
                                0.0});
  task.reset(1);
  task.place({}, {260.0, 0.0});  // 200 px ahead of the sensor at (60, 0)
  EXPECT_EQ(task.observe(), (std::vector<double>{0.0, 200.0 / 240.0, 1.0}));
  EXPECT_NEAR(task.step(std::vector<double>{0.0, -1.0, 1.0}), 1.0, 1e-9);
  EXPECT_NEAR(task.distance(), 200.0 - 34.64101615137754, 1e-9);
  task.place({}, {60.0, 200.0});  // to the left, out of view
  EXPECT_EQ(task.observe(), (std::vector<double>{0.0, 0.0, -1.0}));
  task.place({}, {130.0, 0.0});  // 70 px: one step ends the trial
  task.step(std::vector<double>{0.0, -1.0, 1.0});
  EXPECT_EQ(task.trials_completed(), 1u);
}

TEST(Fetch, PerfectPolicySolvesAndUselessOnesDoNot) {
  FetchTask task;
  for (std::uint64_t seed : {0u, 1u, 77u}) {
    task.reset(seed);
    EXPECT_TRUE(task.solved(fetch_perfect(task))) << seed;
  }
  EXPECT_FALSE(task.solved(constant({0.0, 0.0, 0.0})));
  EXPECT_FALSE(task.solved(constant({0.0, 1.0, -1.0})));  // backward
  EXPECT_FALSE(task.solved(constant({1.0, 1.0, 1.0})));   // spinning
}

// --- draw-square --------------------------------------------------------------------------------

const Scripted kSquarePerfect([](std::span<const double> s) {
  return std::vector<double>{-s[1], s[0]};  // the next corner, counter-clockwise
});

TEST(DrawSquare, WaypointsAreTheSquaresCornersWithThePenDown) {
  DrawSquareTask task;
  const ThingThreeConfig c;
  for (std::size_t i = 0; i < DrawSquareTask::kWaypoints; ++i) {
    const ArmPoints p = forward_kinematics(c, task.waypoint_joints(i));
    const Vec2 corner = DrawSquareTask::corner(i);
    EXPECT_NEAR(p.tool.x, 170.0 + 40.0 * corner.x, 1e-9);
    EXPECT_NEAR(p.tool.y, 40.0 * corner.y, 1e-9);
    EXPECT_NEAR(p.tool.z, 0.0, 1e-9);
  }
  EXPECT_EQ(DrawSquareTask::nearest_waypoint({0.9, -0.1}), 1u);
  EXPECT_EQ(DrawSquareTask::nearest_waypoint({-0.2, 0.3}), 3u);
}

TEST(DrawSquare, RewardsEachCorrectEdgeAndCountsSquares) {
  DrawSquareTask task;
  task.reset(2);
  task.place(0);
  EXPECT_EQ(task.step(std::vector<double>{0.8, -0.9}), 1.0);  // 0 -> 1
  EXPECT_EQ(task.waypoint(), 1u);
  EXPECT_EQ(task.step(std::vector<double>{-1.0, 1.0}), -1.0);  // 1 -> 3, a diagonal
  EXPECT_EQ(task.step(std::vector<double>{-1.0, 1.0}), -1.0);  // staying put
  EXPECT_EQ(task.observe(), (std::vector<double>{-1.0, 1.0}));
  for (int i = 0; i < 4; ++i) EXPECT_EQ(task.step(kSquarePerfect.best_action(task.observe())), 1.0);
  EXPECT_EQ(task.trials_completed(), 1u);
  EXPECT_EQ(task.robot().joints(), task.waypoint_joints(3));
}

TEST(DrawSquare, PerfectPolicySolvesAndUselessOnesDoNot) {
  DrawSquareTask task;
  task.reset(0);
  EXPECT_TRUE(task.solved(kSquarePerfect));
  EXPECT_FALSE(task.solved(constant({0.0, 0.0})));
  EXPECT_FALSE(task.solved(Scripted([](std::span<const double> s) {
    return std::vector<double>{s[1], -s[0]};  // clockwise
  })));
  // Three corners right, one wrong.
  EXPECT_FALSE(task.solved(Scripted([](std::span<const double> s) {
    return s[0] > 0 && s[1] > 0 ? std::vector<double>{1.0, 1.0} : std::vector<double>{-s[1], s[0]};
  })));
}

// --- ping-pong ----------------------------------------------------------------------------------

// Turns toward the sonar that sees the ball until both do, and moves the elbow to where the
// measured range says the ball hangs (a table of range against elbow, for the stance).
Scripted pong_perfect(const PingPongTask& task) {
  return Scripted([&task](std::span<const double> s) {
    const ThingThreeConfig& c = task.robot().config();
    const bool left = s[0] < 1.0, right = s[1] < 1.0;
    double yaw = 0.0;
    if (left && !right) yaw = 0.4;
    if (right && !left) yaw = -0.4;
    double elbow = 0.0;
    if (left || right) {
      const double range = std::min(s[0], s[1]) * c.sonar_max_range;
      double lo = -1.6, hi = 0.0;  // range grows with the elbow: bisect for the ball's elbow
      for (int i = 0; i < 40; ++i) {
        const double mid = 0.5 * (lo + hi);
        const Vec3 p = forward_kinematics(c, PingPongTask::stance(0.0, mid)).tool;
        const double r = norm(p - Vec3{0.0, 0.0, c.sonar_height}) - 20.0;
        (r < range ? lo : hi) = mid;
      }
      const double current = s[2] * 0.8 - 0.8;
      elbow = std::clamp((lo - current) / 0.15, -1.0, 1.0);
      if (std::abs(elbow) < 0.1) elbow = 0.0;
    }
    return std::vector<double>{yaw, elbow};
  });
}

TEST(PingPong, StateAndReward) {
  PingPongTask task;
  task.reset(1);
  const Vec3 ball = forward_kinematics({}, PingPongTask::stance(0.0, -0.4)).tool;
  task.place(0.0, -0.8, ball);
  const std::vector<double> s = task.observe();
  EXPECT_NEAR(s[2], 0.0, 0.05);  // elbow at home, with noise
  EXPECT_LT(s[0], 1.0);          // straight ahead: both sonars see it
  EXPECT_LT(s[1], 1.0);
  const double before = task.distance();
  const double reward = task.step(std::vector<double>{0.0, 1.0});  // the elbow toward it
  EXPECT_GT(reward, 0.0);
  EXPECT_NEAR(reward, (before - task.distance()) / 45.0, 1e-12);
  task.place(0.0, -0.8, forward_kinematics({}, PingPongTask::stance(1.5, -0.8)).tool);
  EXPECT_EQ(task.observe()[0], 1.0);  // far to the left: neither sees it
  EXPECT_EQ(task.observe()[1], 1.0);
}

TEST(PingPong, PerfectPolicySolvesAndUselessOnesDoNot) {
  PingPongTask task;
  for (std::uint64_t seed : {0u, 1u, 77u}) {
    task.reset(seed);
    EXPECT_TRUE(task.solved(pong_perfect(task))) << seed;
  }
  EXPECT_FALSE(task.solved(constant({0.0, 0.0})));
  EXPECT_FALSE(task.solved(constant({1.0, 1.0})));
  EXPECT_FALSE(task.solved(constant({0.0, 1.0})));  // the elbow alone
}

// --- what the training page shows ------------------------------------------------------------

TEST(HardwareTaskScenes, ThingOneAndTwoShowTheirWorldThingThreeHasNone) {
  for (const char* name : {"stay-still", "drive-to-point", "drive-straight", "line-following",
                           "limping-line-following", "fetch"}) {
    SCOPED_TRACE(name);
    auto task = make_task(name);
    task->reset(3);
    ASSERT_NE(task->scene(), nullptr);
    const SceneView view = task->scene_view();
    EXPECT_GT(view.radius, 0.0);
    EXPECT_EQ(view.wheels_plugged.size(), task->spec().action_min.size());
    const bool kiwi = task->spec().action_min.size() == 3;
    EXPECT_EQ(view.wheel_angles.size(), kiwi ? 3u : 0u);
  }
  for (const char* name : {"draw-square", "ping-pong"}) {
    auto task = make_task(name);
    EXPECT_EQ(task->scene(), nullptr) << name;
    EXPECT_FALSE(task->unplug_motor(0)) << name;
    ArmScene arm;
    EXPECT_TRUE(task->arm_scene(arm)) << name;
  }
  for (const char* name : {"stay-still", "fetch", "flash", "line"}) {
    ArmScene arm;
    EXPECT_FALSE(make_task(name)->arm_scene(arm)) << name;
  }
  // Stay-still's state starts with the ambient light, which the page shows as flash's.
  EXPECT_TRUE(make_task("stay-still")->scene_view().shows_light);
  EXPECT_FALSE(make_task("drive-to-point")->scene_view().shows_light);
  // The limping robot starts with wheel 1 unplugged; the healthy one with every wheel.
  auto limping = make_task("limping-line-following");
  limping->reset(3);
  EXPECT_EQ(limping->scene_view().wheels_plugged, (std::vector<bool>{true, false, true}));
}

TEST(HardwareTaskScenes, TheTargetAndTheBallCanBeDraggedAndNothingElse) {
  auto point = make_task("drive-to-point");
  point->reset(3);
  EXPECT_EQ(point->scene_view().draggable, (std::vector<std::string>{"target"}));
  ASSERT_TRUE(point->move_object("target", {250.0, -100.0}));
  EXPECT_EQ(point->scene()->target.position.x, 250.0);
  EXPECT_FALSE(point->move_object("ball", {0.0, 0.0}));
  EXPECT_THROW(point->move_object("target", {NAN, 0.0}), std::invalid_argument);

  FetchTask fetch;
  fetch.reset(3);
  EXPECT_EQ(fetch.scene_view().draggable, (std::vector<std::string>{"ball"}));
  ASSERT_TRUE(fetch.move_object("ball", {60.0, 70.0}));
  EXPECT_EQ(fetch.scene()->ball.position.y, 70.0);
  EXPECT_NEAR(fetch.distance(), norm(Vec2{60.0, 70.0} - fetch.robot().zx_pose().position), 1e-9);
  EXPECT_FALSE(fetch.move_object("target", {0.0, 0.0}));

  auto line = make_task("line-following");
  line->reset(3);
  EXPECT_EQ(line->scene_view().draggable, (std::vector<std::string>{"line"}));
  EXPECT_FALSE(line->move_object("ball", {0.0, 10.0}));
  EXPECT_THROW(line->move_object("line", {0.0, INFINITY}), std::invalid_argument);
}

// A moved line is the taskmaster's line: the reward, the trial end and the next placement follow
// it, and the view centres on the robot's foot on it. The solved predicate keeps its own line.
TEST(HardwareTaskScenes, TheLineCanBeMovedAndTheRewardFollowsIt) {
  LineFollowingTask task(LineFollowingTask::Variant::healthy);
  task.reset(3);
  task.place({{0.0, 200.0}, 0.0});  // on the line once it is moved to y = 200
  ASSERT_TRUE(task.move_object("line", {-500.0, 200.0}));
  EXPECT_EQ(task.scene()->line.point.y, 200.0);
  EXPECT_EQ(task.scene()->line.direction, 0.0);
  EXPECT_EQ(task.scene_view().centre.y, 200.0);
  EXPECT_EQ(task.robot().exact_reading().line, 0);  // the sensor sees it under the robot
  // Driving straight ahead along the moved line: the reward measures from it, not from y = 0.
  const double reward = task.step(std::vector<double>{0.0, -1.0, 1.0});
  const Pose after = task.robot().world().robot;
  EXPECT_NEAR(reward, 0.5 * -std::abs(after.position.y - 200.0) / 34.64101615137754 +
                          0.5 * after.position.x / 34.64101615137754,
              1e-9);
  EXPECT_GT(reward, 0.3);
  // Staying on it ends the trial within the window's 10 steps, and the next placement is beside
  // the moved line: 20-60 px from it, heading within 0.3 rad of its direction.
  const std::uint64_t trials = task.trials_completed();
  for (int i = 0; i < 10 && task.trials_completed() == trials; ++i) {
    task.step(std::vector<double>{0.0, -1.0, 1.0});
  }
  ASSERT_EQ(task.trials_completed(), trials + 1);
  const Pose placed = task.robot().world().robot;
  EXPECT_GE(std::abs(placed.position.y - 200.0), 20.0 - 1e-9);
  EXPECT_LE(std::abs(placed.position.y - 200.0), 60.0 + 1e-9);
  EXPECT_LE(std::abs(placed.heading), 0.3 + 1e-9);
}

TEST(HardwareTaskScenes, MovingTheLineChangesNeitherTheBenchmarkNorTheSolvedPredicate) {
  // The predicate judges on its own line: the perfect policy passes with the task's line moved.
  LineFollowingTask moved(LineFollowingTask::Variant::healthy), kept(LineFollowingTask::Variant::healthy);
  moved.reset(5);
  kept.reset(5);
  ASSERT_TRUE(moved.move_object("line", {0.0, 400.0}));
  EXPECT_TRUE(moved.solved(line_perfect(moved)));
  EXPECT_EQ(moved.solved(line_perfect(moved)), kept.solved(line_perfect(kept)));
  // Untouched, the line is the x axis: the reward is the y-and-x form docs/hardware-tasks.md gives.
  const Pose before = kept.robot().world().robot;
  const double r = kept.step(std::vector<double>{0.3, -0.8, 0.6});
  const Pose after = kept.robot().world().robot;
  EXPECT_EQ(r, 0.5 * (std::abs(before.position.y) - std::abs(after.position.y)) / 34.64101615137754 +
                   0.5 * (after.position.x - before.position.x) / 34.64101615137754);
}

TEST(HardwareTaskScenes, DrawSquareShowsTheArmTheSquareAndThePensPath) {
  DrawSquareTask task;
  task.reset(3);
  task.place(0);
  ArmScene scene;
  ASSERT_TRUE(task.arm_scene(scene));
  ASSERT_EQ(scene.waypoints.size(), 4u);
  EXPECT_EQ(scene.waypoint, std::optional<std::size_t>(0));
  // The corners are the 80 px square 170 px ahead of the base, on the table, counter-clockwise.
  EXPECT_EQ(scene.waypoints[0], (Vec3{130.0, -40.0, 0.0}));
  EXPECT_EQ(scene.waypoints[2], (Vec3{210.0, 40.0, 0.0}));
  // The pen is at waypoint 0: the tool point on the table at that corner.
  EXPECT_NEAR(norm(scene.points.tool - scene.waypoints[0]), 0.0, 1e-6);
  EXPECT_EQ(scene.points.tool, forward_kinematics(scene.config, scene.joints).tool);
  EXPECT_FALSE(scene.ball.present);
  ASSERT_EQ(scene.pen.size(), 1u);
  // Three strokes: 0 -> 1 -> 2 -> 0; the path keeps the newest kPenPath waypoints.
  for (const Vec2 p : {DrawSquareTask::corner(1), DrawSquareTask::corner(2), DrawSquareTask::corner(0)}) {
    task.step(std::vector<double>{p.x, p.y});
  }
  ASSERT_TRUE(task.arm_scene(scene));
  EXPECT_EQ(scene.pen, (std::vector<Vec3>{scene.waypoints[0], scene.waypoints[1], scene.waypoints[2],
                                         scene.waypoints[0]}));
  EXPECT_EQ(scene.waypoint, std::optional<std::size_t>(0));
  for (int i = 0; i < 20; ++i) {
    const Vec2 p = DrawSquareTask::corner((task.waypoint() + 1) % 4);
    task.step(std::vector<double>{p.x, p.y});
  }
  ASSERT_TRUE(task.arm_scene(scene));
  EXPECT_EQ(scene.pen.size(), DrawSquareTask::kPenPath);
  EXPECT_EQ(scene.pen.back(), scene.waypoints[task.waypoint()]);
  EXPECT_TRUE(task.scene_view().draggable.empty());
  EXPECT_FALSE(task.move_object("ball", {100.0, 0.0}));
}

TEST(HardwareTaskScenes, PingPongShowsTheBallAndTheSonarsAndADraggedBallStaysReachable) {
  PingPongTask task;
  task.reset(3);
  ArmScene scene;
  ASSERT_TRUE(task.arm_scene(scene));
  EXPECT_TRUE(scene.ball.present);
  EXPECT_TRUE(scene.waypoints.empty());
  EXPECT_FALSE(scene.waypoint.has_value());
  EXPECT_EQ(scene.sonar, task.robot().reading().sonar);
  EXPECT_EQ(task.scene_view().draggable, (std::vector<std::string>{"ball"}));
  EXPECT_EQ(task.scene_view().centre, (Vec2{0.0, 0.0}));
  EXPECT_EQ(task.scene_view().radius, 120.0 + 120.0 + 60.0 + 40.0);

  // Dragged straight ahead of the base at the stance's middle reach: the ball hangs at yaw 0,
  // where the stance with some elbow in the placements' range puts the paddle.
  const Vec3 home = forward_kinematics(scene.config, PingPongTask::stance(0.0, -0.8)).tool;
  ASSERT_TRUE(task.move_object("ball", {std::hypot(home.x, home.y), 0.0}));
  ASSERT_TRUE(task.arm_scene(scene));
  EXPECT_NEAR(scene.ball.position.y, 0.0, 1e-9);
  EXPECT_NEAR(norm(scene.ball.position - home), 0.0, 2.0);
  // The sonars read the moved ball at once (noise aside), and the reward measures to it.
  EXPECT_NEAR(scene.sonar[0], task.robot().sonar_range(0), 4 * scene.config.sonar_noise + 1e-9);
  EXPECT_NEAR(task.distance(), norm(scene.ball.position - task.robot().points().tool), 1e-9);
  // Far away or behind the base, it still lands on a placement the paddle can reach.
  for (const Vec2 p : {Vec2{5000.0, 3000.0}, Vec2{-10.0, -1.0}, Vec2{0.0, 0.0}, Vec2{-300.0, 0.0}}) {
    ASSERT_TRUE(task.move_object("ball", p));
    const Vec3 ball = task.robot().ball().position;
    bool reachable = false;
    for (double elbow = -1.4; elbow <= -0.2 + 1e-9; elbow += 0.005) {
      const double yaw = std::atan2(ball.y, ball.x);
      if (norm(forward_kinematics(scene.config, PingPongTask::stance(yaw, elbow)).tool - ball) < 2.0) {
        reachable = true;
      }
    }
    EXPECT_TRUE(reachable) << p.x << ", " << p.y;
    EXPECT_LE(std::abs(std::atan2(ball.y, ball.x)), 2.5 + 1e-9);
  }
  EXPECT_THROW(task.move_object("ball", {NAN, 0.0}), std::invalid_argument);
  EXPECT_FALSE(task.move_object("target", {0.0, 0.0}));
}

TEST(HardwareTaskScenes, AnUnpluggedWheelDrivesNothingUntilTheNextReset) {
  DriveStraightTask task;
  task.reset(3);
  for (std::size_t wheel = 0; wheel < 3; ++wheel) ASSERT_TRUE(task.unplug_motor(wheel));
  EXPECT_EQ(task.scene_view().wheels_plugged, (std::vector<bool>{false, false, false}));
  const Pose before = task.robot().world().robot;
  for (int i = 0; i < 5; ++i) task.step(std::vector<double>{1.0, -1.0, 1.0});
  EXPECT_EQ(norm(task.robot().world().robot.position - before.position), 0.0);
  EXPECT_THROW(task.unplug_motor(3), std::out_of_range);
  task.reset(3);
  EXPECT_EQ(task.scene_view().wheels_plugged, (std::vector<bool>{true, true, true}));
}

}  // namespace
}  // namespace fido::sim
