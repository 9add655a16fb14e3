// The retraining scenario (docs/benchmark.md, "Retraining"): the mirrored task, the mirrored view
// of a learner, continue_run, and the accounting of again and fresh.
#include "fido/bench/retraining.h"

#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <stdexcept>
#include <vector>

#include "bench/fake_tasks.h"
#include "fido/bench/bench.h"
#include "fido/bench/run.h"

namespace {

using namespace fido::bench;
using fido::bench::testing::CopyTask;
using fido::bench::testing::make_fake_task;
using fido::bench::testing::PretrainedTask;
using fido::bench::testing::RecordingLearner;
using fido::bench::testing::ScriptedTask;
using Runs = std::vector<std::optional<std::size_t>>;

// Remembers every action it is given; a box of [-30, 30] × [-1, 2]; never solved.
class ActionLog final : public fido::sim::Task {
 public:
  ActionLog() : spec_{"log", 1, {-30.0, -1.0}, {30.0, 2.0}, 1, {}} {}
  const fido::sim::TaskSpec& spec() const override { return spec_; }
  void reset(std::uint64_t seed) override { last_seed = seed; }
  std::vector<double> observe() const override { return {0.25}; }
  double step(std::span<const double> action) override {
    actions.emplace_back(action.begin(), action.end());
    return 0.0;
  }
  bool solved(const fido::Learner&) const override { return false; }
  std::uint64_t trials_completed() const override { return 7; }

  std::vector<std::vector<double>> actions;
  std::uint64_t last_seed = 0;

 private:
  fido::sim::TaskSpec spec_;
};

// Its greedy policy is a fixed function of the state.
class PolicyLearner final : public fido::Learner {
 public:
  using Learner::best_action;
  using Learner::choose_action;
  using Learner::reward;
  explicit PolicyLearner(double (*policy)(double)) : policy_(policy) {}
  std::vector<double> choose_action(std::span<const double> s) override { return best_action(s); }
  std::vector<double> best_action(std::span<const double> s) const override {
    return {policy_(s[0])};
  }
  void reward(double, std::span<const double>) override {}
  void reset() override {}
  fido::LearnerStats stats() const override { return {}; }

 private:
  double (*policy_)(double);
};

TEST(MirrorAction, ReflectsEachDimensionInsideTheBox) {
  const fido::sim::TaskSpec box{"b", 1, {-30.0, -1.0}, {30.0, 2.0}, 1, {}};
  EXPECT_EQ(mirror_action(std::vector<double>{10.0, 2.0}, box), (std::vector<double>{-10.0, -1.0}));
  EXPECT_EQ(mirror_action(std::vector<double>{-30.0, 0.5}, box), (std::vector<double>{30.0, 0.5}));
  // Mirroring twice gives the action back.
  const std::vector<double> a{7.5, 1.25};
  EXPECT_EQ(mirror_action(mirror_action(a, box), box), a);
  // Another size is passed on unchanged, for the task to refuse.
  EXPECT_EQ(mirror_action(std::vector<double>{1.0}, box), (std::vector<double>{1.0}));
}

TEST(MirroredTask, StepGetsTheReflectedActionAndTheRestIsTheInnerTasks) {
  auto inner = std::make_unique<ActionLog>();
  ActionLog* log = inner.get();
  MirroredTask task(std::move(inner));
  EXPECT_EQ(task.spec().name, "log-mirrored");
  EXPECT_EQ(task.spec().action_min, log->spec().action_min);
  EXPECT_EQ(task.spec().action_max, log->spec().action_max);
  EXPECT_EQ(task.spec().state_dims, 1u);
  task.reset(42);
  EXPECT_EQ(log->last_seed, 42u);
  EXPECT_EQ(task.observe(), (std::vector<double>{0.25}));
  EXPECT_EQ(task.trials_completed(), 7u);
  task.step(std::vector<double>{30.0, -1.0});
  task.step(std::vector<double>{0.0, 0.5});
  ASSERT_EQ(log->actions.size(), 2u);
  EXPECT_EQ(log->actions[0], (std::vector<double>{-30.0, 2.0}));
  EXPECT_EQ(log->actions[1], (std::vector<double>{0.0, 0.5}));
  EXPECT_THROW(MirroredTask(nullptr), std::invalid_argument);
}

TEST(MirroredTask, SolvedJudgesTheReflectedGreedyPolicy) {
  // CopyTask is solved by b(v) = v; mirrored in [0, 1], by b(v) = 1 - v.
  const PolicyLearner copy([](double v) { return v; });
  const PolicyLearner opposite([](double v) { return 1.0 - v; });
  CopyTask plain;
  MirroredTask mirrored(std::make_unique<CopyTask>());
  EXPECT_TRUE(plain.solved(copy));
  EXPECT_FALSE(plain.solved(opposite));
  EXPECT_FALSE(mirrored.solved(copy));
  EXPECT_TRUE(mirrored.solved(opposite));
}

TEST(MirroredPolicy, ReflectsBestActionAndRefusesToLearn) {
  const fido::sim::TaskSpec box{"b", 1, {0.0}, {1.0}, 1, {}};
  const PolicyLearner learner([](double v) { return 0.5 * v; });
  MirroredPolicy view(learner, box);
  EXPECT_DOUBLE_EQ(view.best_action({0.4})[0], 0.8);
  EXPECT_THROW(view.choose_action({0.4}), std::logic_error);
  EXPECT_THROW(view.reward(1.0, {0.4}), std::logic_error);
  EXPECT_THROW(view.reset(), std::logic_error);
}

TEST(MirroredTask, APretrainingTaskIsMirroredToo) {
  MirroredTask plain(std::make_unique<ScriptedTask>([](std::uint64_t) { return std::size_t{1}; }));
  EXPECT_EQ(plain.pretraining_task(), nullptr);
  MirroredTask pretrained(std::make_unique<PretrainedTask>(4, 3));
  const auto first = pretrained.pretraining_task();
  ASSERT_NE(first, nullptr);
  EXPECT_EQ(first->spec().name, "scripted-mirrored");
}

TEST(ContinueRun, CountsFromOneWithoutPretrainingOrResettingTheLearner) {
  PretrainedTask task(7, 3);
  RecordingLearner learner;
  learner.reward(0.0, {0.0});  // as if trained before
  const RunResult result = continue_run(task, learner, 100, 5);
  EXPECT_FALSE(result.pretrained);
  EXPECT_EQ(result.iterations, std::optional<std::size_t>(3));
  EXPECT_EQ(learner.rewards.size(), 4u);  // the earlier one, then 3; no pretraining
  EXPECT_EQ(result.train.count(), 3u);
  EXPECT_EQ(task.counted().resets, 1);
  EXPECT_EQ(task.counted().seed(), 5u);
}

TEST(RetrainAfter, ASolvedFirstRunIsTrainedAgainAndAFreshLearnerToo) {
  RecordingLearner trained;
  const RetrainRun run = retrain_after(
      9, trained, std::make_unique<ScriptedTask>([](std::uint64_t) { return std::size_t{4}; }),
      {LearnerKind::fido}, 50, 3);
  EXPECT_EQ(run.first, std::optional<std::size_t>(9));
  EXPECT_FALSE(run.old_policy_passes);  // the new instance has taken no step yet
  EXPECT_EQ(run.again, std::optional<std::size_t>(4));
  EXPECT_EQ(trained.rewards.size(), 4u);  // again trains the same learner
  EXPECT_EQ(run.fresh, std::optional<std::size_t>(4));
}

TEST(RetrainAfter, AnUnsolvedFirstRunIsUnsolvedAgainAndNotTrainedOn) {
  RecordingLearner trained;
  const RetrainRun run = retrain_after(
      std::nullopt, trained,
      std::make_unique<ScriptedTask>([](std::uint64_t) { return std::size_t{2}; }),
      {LearnerKind::fido}, 50, 3);
  EXPECT_FALSE(run.again.has_value());
  EXPECT_FALSE(run.old_policy_passes);
  EXPECT_TRUE(trained.rewards.empty());
  EXPECT_EQ(run.fresh, std::optional<std::size_t>(2));  // the fresh learner runs regardless
}

TEST(RetrainAfter, AnOldPolicyThatStillPassesIsCounted) {
  // CopyTask mirrored is solved by 1 - v; a learner that already acts so passes at once.
  PolicyLearner trained([](double v) { return 1.0 - v; });
  const RetrainRun run = retrain_after(5, trained, std::make_unique<CopyTask>(),
                                       {LearnerKind::discrete}, 3, 1);
  EXPECT_TRUE(run.old_policy_passes);
  EXPECT_EQ(run.again, std::optional<std::size_t>(1));
}

TEST(SummarizeRetraining, CountsAndMediansWithUnsolvedFirstRunsUnsolvedAgain) {
  std::vector<RetrainRun> runs = {
      {3, false, 10, 20},
      {4, true, 1, 30},
      {std::nullopt, false, 5, 25},  // an again figure without a first solve does not count
      {6, false, std::nullopt, std::nullopt},
  };
  const RetrainSummary s = summarize_retraining("flash", {LearnerKind::fido}, runs);
  EXPECT_EQ(s.task, "flash");
  EXPECT_EQ(s.learner, "fido");
  EXPECT_EQ(s.runs, 4u);
  EXPECT_EQ(s.first_solved, 3u);
  EXPECT_EQ(s.old_policy_passes, 1u);
  EXPECT_EQ(s.again_solved, 2u);
  EXPECT_EQ(s.fresh_solved, 3u);
  EXPECT_EQ(s.median_again, std::optional<std::size_t>(10));  // {1, 10, inf, inf}: 2nd
  EXPECT_EQ(s.median_fresh, std::optional<std::size_t>(25));  // {20, 25, 30, inf}: 2nd
  EXPECT_EQ(s.by_run.size(), 4u);
  runs[1].again = std::nullopt;
  EXPECT_FALSE(summarize_retraining("flash", {LearnerKind::fido}, runs).median_again);
}

BenchConfig retrain_config(bool retrain) {
  BenchConfig c;
  c.tasks = {"copy", "scripted"};
  c.learners = {{LearnerKind::fido}, {LearnerKind::discrete}};
  c.runs = 6;
  c.base_seed = 3;
  c.cap = 30;
  c.jobs = 2;
  c.make_task = make_fake_task;
  c.retrain = retrain;
  return c;
}

TEST(RunBench, RetrainLeavesTheFirstSolveFiguresAsTheyAre) {
  const BenchResult without = run_bench(retrain_config(false));
  const BenchResult with = run_bench(retrain_config(true));
  EXPECT_TRUE(without.retraining.empty());
  ASSERT_EQ(with.results.size(), without.results.size());
  for (std::size_t i = 0; i < with.results.size(); ++i) {
    EXPECT_EQ(with.results[i].iterations, without.results[i].iterations) << i;
    EXPECT_EQ(with.results[i].action.count(), without.results[i].action.count()) << i;
  }
  ASSERT_EQ(with.retraining.size(), with.results.size());
  for (std::size_t i = 0; i < with.results.size(); ++i) {
    const RetrainSummary& r = with.retraining[i];
    EXPECT_EQ(r.task, with.results[i].task);
    EXPECT_EQ(r.learner, with.results[i].learner);
    ASSERT_EQ(r.by_run.size(), 6u);
    for (std::size_t run = 0; run < 6; ++run) {
      EXPECT_EQ(r.by_run[run].first, with.results[i].iterations[run]) << r.task << " " << run;
    }
  }
  // The scripted task ignores the learner: again and fresh solve where the first did, at the
  // seed's step; seeds 5 and 10 never.
  const RetrainSummary& scripted = with.retraining[2];
  EXPECT_EQ(scripted.task, "scripted");
  EXPECT_EQ(scripted.first_solved, 5u);
  EXPECT_EQ(scripted.again_solved, 5u);
  EXPECT_EQ(scripted.fresh_solved, 5u);
}

}  // namespace
