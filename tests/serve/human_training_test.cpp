// The training app's promise (README): a person who presses "good" when the simulated robot got
// closer to the target and "bad" otherwise trains it to drive there. This plays that person on the
// drive task, one reward per action as `fido serve` asks by default, and checks the benchmark's
// solved predicate (BENCHMARK.md) over 20 fixed seeds.
#include <gtest/gtest.h>

#include <algorithm>
#include <vector>

#include "fido/control_system.h"
#include "fido/sim/task.h"

namespace {

// Rewards until the greedy policy solves the task, or 0 within `cap`.
int rewards_to_train(const char* task_name, std::uint64_t seed, int cap) {
  auto task = fido::sim::make_task(task_name);
  task->reset(seed);
  fido::ControlSystemConfig c;
  c.state_dims = task->spec().state_dims;
  c.action_min = task->spec().action_min;
  c.action_max = task->spec().action_max;
  c.seed = seed;
  fido::ControlSystem learner(c);
  for (int i = 1; i <= cap; ++i) {
    const auto action = learner.choose_action(task->observe());
    const double progress = task->step(action);  // the taskmaster's graded reward
    learner.reward(progress > 0 ? 1.0 : -1.0, task->observe());  // the person sees only better/worse
    if (task->solved(learner)) return i;
  }
  return 0;
}

TEST(HumanTraining, GoodAndBadAloneTeachDrive) {
  constexpr int kCap = 150;
  std::vector<int> needed;
  int solved = 0;
  for (std::uint64_t seed = 1; seed <= 20; ++seed) {
    const int n = rewards_to_train("drive", seed, kCap);
    solved += n > 0;
    needed.push_back(n > 0 ? n : kCap + 1);
  }
  std::sort(needed.begin(), needed.end());
  // Measured when written: 18/20 within 150, median 24 (graded rewards: 23 on the 400-run bench).
  EXPECT_GE(solved, 16) << "seeds solved within " << kCap;
  EXPECT_LE(needed[10], 40) << "median rewards";
}

}  // namespace
