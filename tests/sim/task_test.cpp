#include "fido/sim/task.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "fido/sim/benchmark_tasks.h"
#include "support/scripted_learner.h"

namespace fido::sim {
namespace {

using Scripted = fido::testing::ScriptedLearner;

// Steers a differential drive toward heading error `error` (rad): spins in place when far off,
// otherwise drives forward turning by exactly `error` this step (turn = 0.75·t rad/step).
std::vector<double> steer(double error) {
  const double t = std::clamp(error / 0.75, -1.0, 1.0);
  if (std::abs(error) > 0.5) return {-t, t};
  const double f = 1.0 - std::abs(t);
  return {f - t, f + t};
}

const Scripted kFlashPerfect([](std::span<const double> s) { return std::vector<double>{s[0]}; });
const Scripted kFloatPerfect([](std::span<const double> s) {
  return std::vector<double>{30.0 * s[0], 30.0 * s[1]};
});
const Scripted kDrivePerfect([](std::span<const double> s) { return steer(std::atan2(s[1], s[0])); });
// Aims at a point 60 px down the line (heading -atan(s/60)), so it approaches steeply when far
// and follows forward when near.
const Scripted kLinePerfect([](std::span<const double> st) {
  const double s = 150.0 * st[0];
  const double psi = std::atan2(st[2], st[1]);
  return steer(wrap_angle(-std::atan(s / 60.0) - psi));
});
const Scripted kZeros([](std::span<const double>) { return std::vector<double>{0.0, 0.0}; });
const Scripted kZero([](std::span<const double>) { return std::vector<double>{0.0}; });

const Scripted& perfect(const std::string& name) {
  if (name == "flash") return kFlashPerfect;
  if (name == "float") return kFloatPerfect;
  if (name == "drive") return kDrivePerfect;
  return kLinePerfect;
}

// docs/benchmark.md's five tasks (the hardware ones have tests of their own).
std::vector<std::string> simulated_tasks() { return task_suites().front().tasks; }

TEST(Tasks, NamesAndSpecs) {
  const std::vector<std::string> names{"flash", "float", "drive", "line", "noisy-line"};
  EXPECT_EQ(simulated_tasks(), names);
  EXPECT_EQ(task_suites().front().name, "simulated");
  const std::vector<std::size_t> dims{1, 2, 2, 3, 4};
  for (std::size_t i = 0; i < names.size(); ++i) {
    const auto task = make_task(names[i]);
    EXPECT_EQ(task->spec().name, names[i]);
    EXPECT_EQ(task->spec().state_dims, dims[i]);
    EXPECT_EQ(task->observe().size(), dims[i]);
  }
  EXPECT_EQ(make_task("flash")->spec().action_min, std::vector<double>{0.0});
  EXPECT_EQ(make_task("flash")->spec().action_max, std::vector<double>{1.0});
  EXPECT_EQ(make_task("float")->spec().action_min, (std::vector<double>{-30.0, -30.0}));
  EXPECT_EQ(make_task("float")->spec().action_max, (std::vector<double>{30.0, 30.0}));
  for (const char* n : {"drive", "line", "noisy-line"}) {
    EXPECT_EQ(make_task(n)->spec().action_min, (std::vector<double>{-1.0, -1.0}));
    EXPECT_EQ(make_task(n)->spec().action_max, (std::vector<double>{1.0, 1.0}));
  }
}

TEST(Tasks, PerfectPolicySolvesEveryTask) {
  for (const std::string& name : simulated_tasks()) {
    const auto task = make_task(name);
    for (std::uint64_t seed : {0u, 1u, 77u}) {
      task->reset(seed);
      EXPECT_TRUE(task->solved(perfect(name))) << name;
    }
  }
}

TEST(Tasks, UselessPolicySolvesNone) {
  for (const std::string& name : simulated_tasks()) {
    const auto task = make_task(name);
    EXPECT_FALSE(task->solved(name == "flash" ? kZero : kZeros)) << name;
  }
  // Driving straight ahead whatever the state reaches few targets and never follows the line.
  const Scripted ahead([](std::span<const double>) { return std::vector<double>{1.0, 1.0}; });
  for (const char* name : {"drive", "line", "noisy-line"}) {
    EXPECT_FALSE(make_task(name)->solved(ahead)) << name;
  }
  // Flash: a constant 0.5 errs by 0.2727 on average.
  const Scripted half([](std::span<const double>) { return std::vector<double>{0.5}; });
  EXPECT_FALSE(make_task("flash")->solved(half));
}

TEST(Tasks, PerfectPolicyCompletesTrialsDuringARun) {
  for (const std::string& name : {std::string("float"), std::string("drive"), std::string("line"),
                                  std::string("noisy-line")}) {
    const auto task = make_task(name);
    task->reset(3);
    double total = 0.0;
    for (int i = 0; i < 500; ++i) total += task->step(perfect(name).best_action(task->observe()));
    EXPECT_GE(task->trials_completed(), 10u) << name;
    EXPECT_GT(total, 0.0) << name;
    task->reset(3);
    EXPECT_EQ(task->trials_completed(), 0u);
  }
}

TEST(Flash, RewardIsOneMinusError) {
  FlashTask task;
  task.set_light(0.3);
  EXPECT_NEAR(task.step(std::vector<double>{0.8}), 0.5, 1e-12);
  EXPECT_EQ(task.world().outputs.led.r, 0.8);
  // A fresh v in [0, 1) each iteration.
  const double v = task.observe()[0];
  EXPECT_GE(v, 0.0);
  EXPECT_LT(v, 1.0);
  EXPECT_NE(v, 0.3);
  // Out of the box: b = 1.7 is clamped to 1.
  task.set_light(0.3);
  EXPECT_NEAR(task.step(std::vector<double>{1.7}), 0.3, 1e-12);
  EXPECT_EQ(task.trials_completed(), 0u);
}

TEST(Float, RewardScaledByLargestStep) {
  FloatTask task;
  // Toward (300, 300) by the box corner (30, 30): d falls from 424.264 to 381.838, by 42.4264 =
  // 30·√2; reward 42.4264/42.43 = 0.99992.
  task.place({}, {300.0, 300.0});
  EXPECT_NEAR(task.step(std::vector<double>{30.0, 30.0}), 0.9999153163137604, 1e-12);
  // Straight at (300, 0) at full speed on one axis: 30/42.43 = 0.70705; clamped from 100.
  task.place({}, {300.0, 0.0});
  EXPECT_NEAR(task.step(std::vector<double>{100.0, 0.0}), 30.0 / 42.43, 1e-12);
  EXPECT_NEAR(task.distance(), 270.0, 1e-12);
  // Away from it: the negative.
  EXPECT_NEAR(task.step(std::vector<double>{-30.0, 0.0}), -30.0 / 42.43, 1e-12);
  // The state is the unit vector to the target.
  task.place({10.0, 10.0}, {-20.0, 50.0});
  const auto s = task.observe();
  EXPECT_NEAR(s[0], -0.6, 1e-12);
  EXPECT_NEAR(s[1], 0.8, 1e-12);
}

TEST(Float, TrialEndsWithinReachAndRestarts) {
  FloatTask task;
  task.place({}, {100.0, 0.0});
  task.step(std::vector<double>{30.0, 0.0});  // d = 70
  EXPECT_EQ(task.trials_completed(), 0u);
  task.step(std::vector<double>{30.0, 0.0});  // d = 40 <= 60: a new placement
  EXPECT_EQ(task.trials_completed(), 1u);
  EXPECT_EQ(task.world().robot.position, (Vec2{0.0, 0.0}));
  EXPECT_GE(task.distance(), 60.0);
  EXPECT_LE(task.distance(), 768.0);
}

TEST(Float, PlacementsLieInTheDisc) {
  FloatTask task;
  for (std::uint64_t seed = 0; seed < 200; ++seed) {
    task.reset(seed);
    EXPECT_GE(task.distance(), 60.0);
    EXPECT_LE(task.distance(), 768.0);
  }
}

TEST(Drive, RewardAndBearing) {
  DriveTask task;
  task.place({{}, 0.0}, {300.0, 0.0});
  EXPECT_NEAR(task.observe()[0], 1.0, 1e-12);
  EXPECT_NEAR(task.step(std::vector<double>{1.0, 1.0}), 1.0, 1e-12);  // 30 px closer / 30
  EXPECT_NEAR(task.step(std::vector<double>{-1.0, 1.0}), 0.0, 1e-12);  // spin in place
  // Now heading 0.75: the target is at bearing -0.75.
  EXPECT_NEAR(task.observe()[0], std::cos(-0.75), 1e-12);
  EXPECT_NEAR(task.observe()[1], std::sin(-0.75), 1e-12);
  // Facing +y, the target (0, 300) dead ahead; backing off at full speed: -1.
  task.place({{}, kPi / 2}, {0.0, 300.0});
  EXPECT_NEAR(task.step(std::vector<double>{-1.0, -1.0}), -1.0, 1e-12);
  // Target to the left.
  task.place({{}, 0.0}, {0.0, 300.0});
  EXPECT_NEAR(task.observe()[1], 1.0, 1e-12);
}

TEST(Drive, TrialEndsWithinReach) {
  DriveTask task;
  task.place({{}, 0.0}, {100.0, 0.0});
  task.step(std::vector<double>{1.0, 1.0});
  EXPECT_EQ(task.trials_completed(), 0u);
  task.step(std::vector<double>{1.0, 1.0});
  EXPECT_EQ(task.trials_completed(), 1u);
  EXPECT_GE(task.distance(), 60.0);
}

TEST(Line, RewardHasNearingAndProgressTerms) {
  LineTask task(false);
  // Along the line at full speed, 200 px above it: progress 30, nearing 0 → 0.5·30/30 = 0.5.
  task.place({{0.0, 200.0}, 0.0});
  EXPECT_NEAR(task.step(std::vector<double>{1.0, 1.0}), 0.5, 1e-12);
  // Straight down at it: nearing 30, progress 0 → 0.5.
  task.place({{0.0, 200.0}, -kPi / 2});
  EXPECT_NEAR(task.step(std::vector<double>{1.0, 1.0}), 0.5, 1e-12);
  // At -45°: both 30/√2 → 0.5·(21.213/30)·2 = 0.70711.
  task.place({{0.0, 200.0}, -kPi / 4});
  EXPECT_NEAR(task.step(std::vector<double>{1.0, 1.0}), 1.0 / std::sqrt(2.0), 1e-12);
  // Below the line, backing away along -x: nearing 0, progress -30 → -0.5.
  task.place({{0.0, -200.0}, 0.0});
  EXPECT_NEAR(task.step(std::vector<double>{-1.0, -1.0}), -0.5, 1e-12);
}

TEST(Line, StateIsClampedOffsetAndRelativeHeading) {
  LineTask task(false);
  task.place({{0.0, 75.0}, 0.5});
  auto s = task.observe();
  EXPECT_NEAR(s[0], 0.5, 1e-12);
  EXPECT_NEAR(s[1], std::cos(0.5), 1e-12);
  EXPECT_NEAR(s[2], std::sin(0.5), 1e-12);
  task.place({{0.0, -400.0}, 0.0});
  EXPECT_EQ(task.observe()[0], -1.0);
}

TEST(Line, TrialEndsAfterTenForwardStepsOnTheLine) {
  LineTask task(false);
  task.place({{0.0, 10.0}, 0.0});
  for (int i = 0; i < 9; ++i) task.step(std::vector<double>{1.0, 1.0});
  EXPECT_EQ(task.trials_completed(), 0u);
  task.step(std::vector<double>{1.0, 1.0});
  EXPECT_EQ(task.trials_completed(), 1u);
  const double s = task.world().robot.position.y;
  EXPECT_GE(std::abs(s), 100.0);
  EXPECT_LE(std::abs(s), 300.0);
  // 9 px/step is not moving forward enough; 10.2 px/step is.
  task.place({{0.0, 10.0}, 0.0});
  for (int i = 0; i < 50; ++i) task.step(std::vector<double>{0.3, 0.3});
  EXPECT_EQ(task.trials_completed(), 1u);
  task.place({{0.0, 10.0}, 0.0});
  for (int i = 0; i < 10; ++i) task.step(std::vector<double>{0.34, 0.34});
  EXPECT_EQ(task.trials_completed(), 2u);
  // Standing still on the line never ends a trial; neither does driving backward.
  task.place({{0.0, 0.0}, 0.0});
  for (int i = 0; i < 50; ++i) task.step(std::vector<double>{0.0, 0.0});
  for (int i = 0; i < 50; ++i) task.step(std::vector<double>{-1.0, -1.0});
  EXPECT_EQ(task.trials_completed(), 2u);
}

TEST(Line, LeavingTheBandRestartsTheCount) {
  // 5 steps in the band, one at |s| = 61, then 9 in it: not yet 10 consecutive; the 10th ends it.
  LineTask::Window w;
  for (int i = 0; i < 5; ++i) EXPECT_FALSE(w.record(0.0, 30.0));
  EXPECT_FALSE(w.record(-61.0, 30.0));
  for (int i = 0; i < 9; ++i) EXPECT_FALSE(w.record(60.0, 30.0));
  EXPECT_TRUE(w.record(-60.0, 30.0));
}

TEST(Line, MeanProgressIsOverTheLastTenSteps) {
  // Slow steps leave the window: after 3 slow (5 px) steps, 10 more at 10 px pass.
  LineTask::Window w;
  for (int i = 0; i < 3; ++i) EXPECT_FALSE(w.record(0.0, 5.0));
  for (int i = 0; i < 9; ++i) EXPECT_FALSE(w.record(0.0, 10.0));  // mean (5 + 9·10)/10 = 9.5
  EXPECT_TRUE(w.record(0.0, 10.0));                                 // mean 10
  // Fast steps make up for a backward one: mean (9·12 - 5)/10 = 10.3.
  LineTask::Window v;
  EXPECT_FALSE(v.record(0.0, -5.0));
  for (int i = 0; i < 8; ++i) EXPECT_FALSE(v.record(0.0, 12.0));
  EXPECT_TRUE(v.record(0.0, 12.0));
}

TEST(Line, PlacementsFollowTheSpec) {
  LineTask task(false);
  int above = 0;
  for (std::uint64_t seed = 0; seed < 200; ++seed) {
    task.reset(seed);
    const Pose& p = task.world().robot;
    EXPECT_GE(std::abs(p.position.y), 100.0);
    EXPECT_LE(std::abs(p.position.y), 300.0);
    EXPECT_GT(p.heading, -kPi);
    EXPECT_LE(p.heading, kPi);
    above += p.position.y > 0;
  }
  EXPECT_GT(above, 70);
  EXPECT_LT(above, 130);
}

TEST(NoisyLine, AppendsAFreshUniformInputEveryStep) {
  LineTask task(true);
  task.reset(11);
  std::vector<double> seen;
  for (int i = 0; i < 100; ++i) {
    const auto s = task.observe();
    ASSERT_EQ(s.size(), 4u);
    EXPECT_GE(s[3], -1.0);
    EXPECT_LE(s[3], 1.0);
    seen.push_back(s[3]);
    task.step(std::vector<double>{0.2, 0.1});
  }
  std::sort(seen.begin(), seen.end());
  EXPECT_EQ(std::adjacent_find(seen.begin(), seen.end()), seen.end());
  EXPECT_LT(seen.front(), -0.8);
  EXPECT_GT(seen.back(), 0.8);
}

TEST(NoisyLine, PolicyThatFollowsTheNoiseFails) {
  // A policy that obeys the noise input rather than the line cannot solve it.
  const Scripted noise_driven([](std::span<const double> s) {
    return std::vector<double>{s[3], -s[3]};
  });
  EXPECT_FALSE(make_task("noisy-line")->solved(noise_driven));
}

TEST(Tasks, UnknownNameThrowsListingValidOnes) {
  try {
    (void)make_task("nope");
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("nope"), std::string::npos);
    for (const std::string& n : task_names()) EXPECT_NE(what.find(n), std::string::npos) << n;
  }
}

TEST(Tasks, BadActionsThrowAndChangeNothing) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  for (const std::string& name : task_names()) {
    const auto task = make_task(name);
    task->reset(9);
    const auto before = task->observe();
    const std::size_t n = task->spec().action_min.size();
    EXPECT_THROW(task->step(std::vector<double>(n + 1, 0.0)), std::invalid_argument) << name;
    EXPECT_THROW(task->step(std::vector<double>{}), std::invalid_argument) << name;
    std::vector<double> bad(n, 0.0);
    bad[n - 1] = nan;
    EXPECT_THROW(task->step(bad), std::invalid_argument) << name;
    bad[n - 1] = inf;
    EXPECT_THROW(task->step(bad), std::invalid_argument) << name;
    EXPECT_EQ(task->observe(), before) << name;
    // A learner answering with the wrong size is a bad argument too.
    const Scripted wrong([n](std::span<const double>) { return std::vector<double>(n + 1, 0.0); });
    EXPECT_THROW((void)task->solved(wrong), std::invalid_argument) << name;
  }
}

}  // namespace
}  // namespace fido::sim
