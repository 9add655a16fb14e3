// The training app's promise (README): a person who presses "good" when the simulated robot got
// closer to the target and "bad" otherwise trains it to drive there. These tests play that person
// on the drive task, one reward per action as `fido serve` asks by default, over fixed seeds.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

#include "fido/control_system.h"
#include "fido/rng.h"
#include "fido/sim/benchmark_tasks.h"

namespace {

// A person's verdict on one step, from the taskmaster's graded reward (progress / 30 px):
// good when the robot came at least `threshold` · 30 px closer, bad otherwise.
double press(double progress, double threshold) { return progress > threshold ? 1.0 : -1.0; }

fido::ControlSystem new_learner(const fido::sim::Task& task, std::uint64_t seed) {
  fido::ControlSystemConfig c;
  c.state_dims = task.spec().state_dims;
  c.action_min = task.spec().action_min;
  c.action_max = task.spec().action_max;
  c.seed = seed;
  return fido::ControlSystem(c);
}

// Of 20 starts (random heading, target 100-700 px away), how many the greedy policy drives to
// within 80 steps: how well the robot drives after training, not only whether it once passed.
int starts_reached(const fido::Learner& learner) {
  fido::Rng rng(777);
  int reached = 0;
  for (int i = 0; i < 20; ++i) {
    fido::sim::DriveTask task;
    const double r = 100.0 + 600.0 * std::sqrt(rng.uniform()), angle = 2.0 * M_PI * rng.uniform();
    task.place({{0.0, 0.0}, M_PI - 2.0 * M_PI * rng.uniform()},
               {r * std::cos(angle), r * std::sin(angle)});
    for (int step = 0; step < 80 && task.trials_completed() == 0; ++step) {
      task.step(learner.best_action(task.observe()));
    }
    reached += task.trials_completed() > 0;
  }
  return reached;
}

// Rewards until the benchmark's solved predicate (docs/benchmark.md) first holds, or 0 within
// `cap`.
TEST(HumanTraining, GoodAndBadAloneTeachDriveToPassTheBenchmarkTest) {
  constexpr int kCap = 150;
  std::vector<int> needed;
  int solved = 0;
  for (std::uint64_t seed = 1; seed <= 20; ++seed) {
    fido::sim::DriveTask task;
    task.reset(seed);
    fido::ControlSystem learner = new_learner(task, seed);
    int n = 0;
    for (int i = 1; i <= kCap && n == 0; ++i) {
      const double verdict = press(task.step(learner.choose_action(task.observe())), 0.0);
      learner.reward(verdict, task.observe());  // the state after the step
      if (task.solved(learner)) n = i;
    }
    solved += n > 0;
    needed.push_back(n > 0 ? n : kCap + 1);
  }
  std::sort(needed.begin(), needed.end());
  // Measured: 18/20 within 150, median 33 (over 200 seeds, 189 within 150 and median 24).
  EXPECT_GE(solved, 16) << "seeds solved within " << kCap;
  EXPECT_LE(needed[10], 40) << "median rewards";
}

// Passing the test once is not driving well. A person who asks for speed (good only for a step
// that came at least 9 px closer) gets a robot that reaches the target from most starts after 150
// presses; one who presses good for any progress teaches direction but not speed.
TEST(HumanTraining, AskingForSpeedTeachesTheRobotToReachTheTarget) {
  double demanding = 0.0, lenient = 0.0;
  constexpr int kSeeds = 20;
  for (std::uint64_t seed = 1; seed <= kSeeds; ++seed) {
    for (double threshold : {0.3, 0.0}) {
      fido::sim::DriveTask task;
      task.reset(seed);
      fido::ControlSystem learner = new_learner(task, seed);
      for (int i = 0; i < 150; ++i) {
        const double verdict = press(task.step(learner.choose_action(task.observe())), threshold);
        learner.reward(verdict, task.observe());  // the state after the step
      }
      (threshold > 0 ? demanding : lenient) += starts_reached(learner) / 20.0 / kSeeds;
    }
  }
  // Measured (20 seeds, as here): 54% of starts reached by the demanding person's robot, 41% by
  // the lenient one's; over 32 seeds 60% and 42%.
  EXPECT_GE(demanding, 0.45);
  EXPECT_GT(demanding, lenient);
  std::printf("starts reached after 150 presses: demanding %.0f%%, lenient %.0f%%\n",
              100 * demanding, 100 * lenient);
}

}  // namespace
