// The kernel learner on the benchmark's five simulated tasks (docs/benchmark.md) and two hardware
// tasks (docs/hardware-tasks.md), by the
// benchmark's own protocol (bench::run_one), over 40 fixed seeds each: every task is solved on
// nearly every seed, within bars looser than the 400-run bounds of the README (a 40-run median
// moves by several rewards between seed sets).
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <optional>
#include <string>
#include <vector>

#include "fido/bench/live.h"
#include "fido/bench/run.h"
#include "fido/kernel_q_learner.h"
#include "fido/sim/task.h"

namespace {

struct Outcome {
  std::size_t solved = 0;
  std::size_t median = 0;  // of solved-or-cap iterations
};

Outcome run_task(const std::string& name, std::size_t runs) {
  std::vector<std::size_t> iterations;
  Outcome out;
  for (std::uint64_t seed = 1; seed <= runs; ++seed) {
    auto task = fido::sim::make_task(name);
    fido::KernelQLearnerConfig c;
    c.state_dims = task->spec().state_dims;
    c.action_min = task->spec().action_min;
    c.action_max = task->spec().action_max;
    c.seed = seed;
    fido::KernelQLearner learner(c);
    const auto result = fido::bench::run_one(*task, learner, 500, seed);
    out.solved += result.iterations.has_value();
    iterations.push_back(result.iterations.value_or(501));
  }
  std::sort(iterations.begin(), iterations.end());
  out.median = iterations[(iterations.size() - 1) / 2];
  return out;
}

void expect_learns(const std::string& name, std::size_t min_solved, std::size_t max_median) {
  const Outcome o = run_task(name, 40);
  std::printf("%s: %zu of 40 solved, median %zu rewards\n", name.c_str(), o.solved, o.median);
  EXPECT_GE(o.solved, min_solved) << name;
  EXPECT_LE(o.median, max_median) << name << ": median rewards to solve";
}

TEST(KernelLearning, Flash) { expect_learns("flash", 39, 12); }
TEST(KernelLearning, Float) { expect_learns("float", 39, 12); }
TEST(KernelLearning, Drive) { expect_learns("drive", 39, 14); }
// Seeds 1-40 with the local scale searched (the default): line 40/40 at median 33, noisy-line
// 40/40 at 42 (before, with it fixed at 1, the bars were 80).
TEST(KernelLearning, Line) { expect_learns("line", 38, 50); }
TEST(KernelLearning, NoisyLine) { expect_learns("noisy-line", 38, 55); }

// The two hardware tasks whose best action is the same in every state, which the shared action
// term is for. Seeds 1-40 measured 40/40 at median 12 (stay-still) and 40/40 at median 28
// (drive-straight); when the term was new (the local scale fixed at 1, the action length-scale
// never held) 40/40 at 27 and at 41, and without the term (shared_action_weights {0}) 40/40 at 94
// and 33/40 at 133.
TEST(KernelLearning, StayStill) { expect_learns("stay-still", 39, 20); }
TEST(KernelLearning, DriveStraight) { expect_learns("drive-straight", 37, 80); }

// Live training (the simulated late person, fido bench --person live) on line: the searched local
// scale (the default, as live_training_config() has it) against one fixed at 1, on the same 20
// seeds. Measured on seeds 1-20: medians 57 against 73 rewards (ping-pong: 35 against 50; flash
// on seeds 1-30 ties at 43, though at 100 runs it is 35 against 51).
TEST(KernelLearning, LiveLineSearchingTheLocalScale) {
  const auto median_rewards = [](bool searched) {
    std::vector<std::size_t> rewards;
    for (std::uint64_t seed = 1; seed <= 20; ++seed) {
      auto task = fido::sim::make_task("line");
      fido::KernelQLearnerConfig c;
      c.state_dims = task->spec().state_dims;
      c.action_min = task->spec().action_min;
      c.action_max = task->spec().action_max;
      c.seed = seed;
      if (!searched) c.local_variance_scales = {1.0};
      fido::KernelQLearner learner(c);
      const auto run = fido::bench::run_live(*task, learner, fido::bench::LivePersonConfig{}, 300, seed);
      rewards.push_back(run.rewards.value_or(301));
    }
    std::sort(rewards.begin(), rewards.end());
    return rewards[(rewards.size() - 1) / 2];
  };
  const std::size_t fixed = median_rewards(false), searched = median_rewards(true);
  std::printf("live line, 20 seeds: median %zu rewards (local scale searched) against %zu (fixed at 1)\n",
              searched, fixed);
  EXPECT_LT(searched, fixed);
}

}  // namespace
