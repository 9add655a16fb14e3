// The protocol of one run (docs/benchmark.md, "Protocol") and the timing statistics.
#include "fido/bench/run.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstddef>
#include <stdexcept>
#include <vector>

#include "bench/fake_tasks.h"
#include "fido/bench/latency_stats.h"

namespace {

using fido::bench::LatencyStats;
using fido::bench::run_one;
using fido::bench::testing::RecordingLearner;
using fido::bench::testing::ScriptedTask;

TEST(RunOne, SolvedAtIterationKWhenPredicateFlipsAtK) {
  for (std::size_t k : {1u, 2u, 7u, 500u}) {
    ScriptedTask task([k](std::uint64_t) { return k; });
    RecordingLearner learner;
    const auto result = run_one(task, learner, 500, 3);
    ASSERT_TRUE(result.iterations.has_value()) << "k = " << k;
    EXPECT_EQ(*result.iterations, k);
    EXPECT_EQ(result.iterations_run, k);
    EXPECT_EQ(task.steps(), k);
    EXPECT_EQ(learner.rewards.size(), k);
    EXPECT_EQ(task.solved_calls, static_cast<int>(k));  // once after every reward iteration
    EXPECT_EQ(result.action.count(), k);
    EXPECT_EQ(result.train.count(), k);
  }
}

TEST(RunOne, UnsolvedRunStopsAtTheCap) {
  ScriptedTask task([](std::uint64_t) { return std::size_t{0}; });
  RecordingLearner learner;
  const auto result = run_one(task, learner, 37, 3);
  EXPECT_FALSE(result.iterations.has_value());
  EXPECT_EQ(result.iterations_run, 37u);
  EXPECT_EQ(task.steps(), 37u);
  EXPECT_EQ(learner.rewards.size(), 37u);
}

TEST(RunOne, SolvedOneIterationAfterTheCapIsUnsolved) {
  ScriptedTask task([](std::uint64_t) { return std::size_t{11}; });
  RecordingLearner learner;
  const auto result = run_one(task, learner, 10, 3);
  EXPECT_FALSE(result.iterations.has_value());
  EXPECT_EQ(task.steps(), 10u);
}

TEST(RunOne, ResetsTheTaskWithTheRunSeedOnce) {
  ScriptedTask task([](std::uint64_t seed) { return static_cast<std::size_t>(seed); });
  RecordingLearner learner;
  const auto result = run_one(task, learner, 100, 42);
  EXPECT_EQ(task.resets, 1);
  EXPECT_EQ(task.seed(), 42u);
  EXPECT_EQ(result.iterations, std::optional<std::size_t>(42));
}

TEST(RunOne, RewardGetsTheStateAfterTheActionAndTheNextChoiceTheSameState) {
  ScriptedTask task([](std::uint64_t) { return std::size_t{5}; });
  RecordingLearner learner;
  run_one(task, learner, 100, 1);
  ASSERT_EQ(learner.calls.size(), 10u);
  for (std::size_t i = 0; i < 10; ++i) {
    EXPECT_EQ(learner.calls[i], i % 2 == 0 ? "choose" : "reward");
  }
  ASSERT_EQ(learner.chosen_states.size(), 5u);
  ASSERT_EQ(learner.rewarded_states.size(), 5u);
  for (std::size_t i = 0; i < 5; ++i) {
    // The state is steps / 1000: choice i sees i steps done, its reward i + 1.
    EXPECT_DOUBLE_EQ(learner.chosen_states[i][0], static_cast<double>(i) / 1000.0);
    EXPECT_DOUBLE_EQ(learner.rewarded_states[i][0], static_cast<double>(i + 1) / 1000.0);
    if (i + 1 < 5) {
      EXPECT_EQ(learner.chosen_states[i + 1], learner.rewarded_states[i]);
    }
    EXPECT_DOUBLE_EQ(learner.rewards[i], 0.5);
  }
}

TEST(RunOne, TheSolvedPredicateIsNotTimed) {
  ScriptedTask task([](std::uint64_t) { return std::size_t{0}; });
  task.solved_delay_us = 3000.0;
  RecordingLearner learner;
  const auto result = run_one(task, learner, 10, 1);
  // If solved() (3 ms each) were counted in either figure, its mean would exceed 3 ms.
  EXPECT_LT(result.train.mean_us(), 1500.0);
  EXPECT_LT(result.action.mean_us(), 1500.0);
}

// Rewards each step with its own number (1, 2, ...), so a test can see which step's reward the
// learner got; never solved.
class NumberedTask final : public fido::sim::Task {
 public:
  explicit NumberedTask(std::size_t actions_per_reward) {
    spec_.name = "numbered";
    spec_.state_dims = 1;
    spec_.action_min = {0.0};
    spec_.action_max = {1.0};
    spec_.actions_per_reward = actions_per_reward;
  }
  const fido::sim::TaskSpec& spec() const override { return spec_; }
  void reset(std::uint64_t) override { steps_ = 0; }
  std::vector<double> observe() const override { return {static_cast<double>(steps_)}; }
  double step(std::span<const double>) override { return static_cast<double>(++steps_); }
  bool solved(const fido::Learner&) const override { return false; }
  std::uint64_t trials_completed() const override { return 0; }

 private:
  fido::sim::TaskSpec spec_;
  std::size_t steps_ = 0;
};

TEST(RunOne, ActionsPerRewardTakesKActionsAndRewardsTheLast) {
  NumberedTask task(4);
  RecordingLearner learner;
  const auto result = run_one(task, learner, 3, 1);
  EXPECT_EQ(learner.calls.size(), 15u);  // 3 × (4 choices, 1 reward)
  for (std::size_t i = 0; i < learner.calls.size(); ++i) {
    EXPECT_EQ(learner.calls[i], i % 5 == 4 ? "reward" : "choose") << i;
  }
  // The rewards are those of steps 4, 8 and 12, each with the state after its step.
  EXPECT_EQ(learner.rewards, (std::vector<double>{4.0, 8.0, 12.0}));
  ASSERT_EQ(learner.rewarded_states.size(), 3u);
  EXPECT_EQ(learner.rewarded_states[1][0], 8.0);
  EXPECT_EQ(learner.chosen_states[5][0], 5.0);  // each choice sees the state its step left
  EXPECT_EQ(result.iterations_run, 3u);
  EXPECT_EQ(result.action.count(), 12u);
  EXPECT_EQ(result.train.count(), 3u);
}

TEST(RunOne, ZeroActionsPerRewardIsRefused) {
  NumberedTask task(0);
  RecordingLearner learner;
  EXPECT_THROW(run_one(task, learner, 3, 1), std::invalid_argument);
}

TEST(RunOne, ActionsPerRewardCountsRewardIterationsTowardTheSolve) {
  ScriptedTask task([](std::uint64_t) { return std::size_t{8}; });  // solved from step 8 on
  task.set_actions_per_reward(4);
  RecordingLearner learner;
  const auto result = run_one(task, learner, 100, 1);
  EXPECT_EQ(result.iterations, std::optional<std::size_t>(2));
  EXPECT_EQ(task.steps(), 8u);
}

TEST(RunOne, APretrainedTaskTrainsTheLearnerFirstUncountedAndUntimed) {
  using fido::bench::testing::PretrainedTask;
  PretrainedTask task(7, 3);
  RecordingLearner learner;
  const auto result = run_one(task, learner, 100, 5);
  EXPECT_TRUE(result.pretrained);
  EXPECT_EQ(result.pretraining_iterations, std::optional<std::size_t>(7));
  EXPECT_EQ(result.iterations, std::optional<std::size_t>(3));
  EXPECT_EQ(learner.rewards.size(), 10u);  // the same learner: 7 rewards, then 3
  EXPECT_EQ(result.action.count(), 3u);
  EXPECT_EQ(result.train.count(), 3u);
  EXPECT_EQ(task.counted().resets, 1);
  EXPECT_EQ(task.counted().seed(), 5u);
  // The counted phase starts from its own reset: its first choice sees step 0.
  EXPECT_EQ(learner.chosen_states[7][0], 0.0);
}

TEST(RunOne, AnUnsolvedPretrainingStillRunsTheCountedPhase) {
  using fido::bench::testing::PretrainedTask;
  PretrainedTask task(0, 2);
  RecordingLearner learner;
  const auto result = run_one(task, learner, 20, 1);
  EXPECT_TRUE(result.pretrained);
  EXPECT_FALSE(result.pretraining_iterations.has_value());
  EXPECT_EQ(result.iterations, std::optional<std::size_t>(2));
  EXPECT_EQ(learner.rewards.size(), 22u);
}

TEST(RunOne, APlainTaskHasNoPretraining) {
  ScriptedTask task([](std::uint64_t) { return std::size_t{2}; });
  RecordingLearner learner;
  EXPECT_FALSE(run_one(task, learner, 20, 1).pretrained);
}

TEST(LatencyStats, EmptyIsZero) {
  const LatencyStats s;
  EXPECT_EQ(s.count(), 0u);
  EXPECT_EQ(s.mean_us(), 0.0);
  EXPECT_EQ(s.quantile_us(0.99), 0.0);
}

TEST(LatencyStats, QuantileIsNearestRankWithinOnePercent) {
  LatencyStats s;
  for (int i = 1; i <= 1000; ++i) s.add(static_cast<double>(i));
  EXPECT_EQ(s.count(), 1000u);
  EXPECT_DOUBLE_EQ(s.mean_us(), 500.5);
  EXPECT_NEAR(s.quantile_us(0.99), 990.0, 990.0 * 0.01);
  EXPECT_NEAR(s.quantile_us(0.5), 500.0, 500.0 * 0.01);
  EXPECT_DOUBLE_EQ(s.quantile_us(1.0), 1000.0);  // clamped to the observed maximum
  EXPECT_DOUBLE_EQ(s.quantile_us(0.0), 1.0);     // and minimum
  EXPECT_THROW(s.quantile_us(1.5), std::invalid_argument);
}

TEST(LatencyStats, MergeEqualsAddingEverything) {
  LatencyStats a, b, all;
  for (int i = 0; i < 300; ++i) {
    const double v = 0.5 + std::fmod(i * 7.3, 120.0);
    (i % 3 == 0 ? a : b).add(v);
    all.add(v);
  }
  a.merge(b);
  EXPECT_EQ(a.count(), all.count());
  EXPECT_NEAR(a.sum_us(), all.sum_us(), 1e-9);
  EXPECT_DOUBLE_EQ(a.quantile_us(0.99), all.quantile_us(0.99));
  EXPECT_DOUBLE_EQ(a.max_us(), all.max_us());
  EXPECT_DOUBLE_EQ(a.min_us(), all.min_us());
}

TEST(LatencyStats, SingleSampleIsExact) {
  LatencyStats s;
  s.add(3.7);
  EXPECT_DOUBLE_EQ(s.quantile_us(0.99), 3.7);
}

}  // namespace
