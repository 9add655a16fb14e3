// The simulated late person (fido bench --person live) on a fake task: the reward timing it
// promises, determinism across --jobs, and the fields it reports.
#include "fido/bench/live.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <memory>
#include <stdexcept>
#include <vector>

#include "bench/fake_tasks.h"
#include "fido/bench/learners.h"

namespace fido::bench {
namespace {

BenchConfig copy_config(std::size_t jobs) {
  BenchConfig config;
  config.tasks = {"copy"};
  config.learners = {{LearnerKind::kernel}, {LearnerKind::fido}};
  config.runs = 3;
  config.cap = 15;
  config.jobs = jobs;
  config.make_task = [](std::string_view) { return std::make_unique<testing::CopyTask>(); };
  return config;
}

TEST(LivePerson, RewardsComeEverySecondPlusMinusAThirdForAnActionAFewTenthsBefore) {
  testing::CopyTask task;
  sim::TaskSpec spec = task.spec();
  auto learner = make_learner({LearnerKind::kernel}, spec, 5);
  const LiveRunResult run = run_live(task, *learner, LivePersonConfig{}, 60, 5);
  // The run ends when the task is solved (14 rewards for this learner and seed): enough to check
  // every delay and interval below.
  ASSERT_GE(run.delays.size(), 10u);
  for (double d : run.delays) {
    EXPECT_GE(d, 0.3);
    EXPECT_LT(d, 0.9);
  }
  for (double i : run.intervals) {
    EXPECT_GE(i, 0.7 - 1e-9);
    EXPECT_LE(i, 1.3 + 1e-9);
  }
  // At 10 Hz with the default window each reward reaches about 8 or 9 transitions.
  const double per_reward = static_cast<double>(run.learn_calls) / static_cast<double>(run.rewards_run);
  EXPECT_GT(per_reward, 7.0);
  EXPECT_LT(per_reward, 10.0);
}

TEST(LivePerson, FiguresDoNotDependOnJobs) {
  const LiveBenchResult one = run_live_bench(copy_config(1), LivePersonConfig{});
  const LiveBenchResult two = run_live_bench(copy_config(2), LivePersonConfig{});
  ASSERT_EQ(one.results.size(), 2u);
  for (std::size_t i = 0; i < one.results.size(); ++i) {
    EXPECT_EQ(one.results[i].rewards, two.results[i].rewards);
    EXPECT_EQ(one.results[i].seconds, two.results[i].seconds);
    EXPECT_EQ(one.results[i].lockstep, two.results[i].lockstep);
  }
  EXPECT_EQ(live_bench_json(one), live_bench_json(two));
}

TEST(LivePerson, ReportsRewardsSecondsAndLockstepBeside) {
  const LiveBenchResult result = run_live_bench(copy_config(2), LivePersonConfig{});
  const LivePairSummary* kernel = result.find("copy", "kernel");
  ASSERT_NE(kernel, nullptr);
  EXPECT_EQ(kernel->runs, 3u);
  EXPECT_EQ(kernel->rewards.size(), 3u);
  EXPECT_EQ(kernel->lockstep.size(), 3u);
  EXPECT_GT(kernel->mean_learn_calls_per_reward, 0.0);
  const std::string text = live_report_text(result);
  for (const char* field : {"median", "p90", "median s", "lockstep", "ratio", "learns/rwd"}) {
    EXPECT_NE(text.find(field), std::string::npos) << field;
  }
  const std::string json = live_bench_json(result);
  for (const char* field : {"\"median_rewards\"", "\"median_seconds\"",
                            "\"lockstep_median_rewards\"", "\"credit_rule\": \"default\""}) {
    EXPECT_NE(json.find(field), std::string::npos) << field;
  }
}

TEST(LivePerson, RefusesALearnerWithoutLearnAndABadPerson) {
  BenchConfig config = copy_config(1);
  config.learners = {{LearnerKind::discrete}};
  EXPECT_THROW(run_live_bench(config, LivePersonConfig{}), std::invalid_argument);
  LivePersonConfig person;
  person.delay_max = person.delay_min;
  EXPECT_THROW(run_live_bench(copy_config(1), person), std::invalid_argument);
  person = {};
  person.rate = 0.0;
  EXPECT_THROW(person.validate(), std::invalid_argument);
  person = {};
  person.explore = LiveExplorerConfig{.mode = ExploreMode::hold, .hold = -1.0};
  EXPECT_THROW(person.validate(), std::invalid_argument);
}

// --explore reaches the live loop: with a choice held for the whole run, the kernel learner
// explores once per run, so it learns other points than exploring at every step.
TEST(LivePerson, TheExploreModeIsTheLoops) {
  LivePersonConfig every, held;
  every.explore = LiveExplorerConfig{};
  held.explore = {.mode = ExploreMode::hold, .hold = 1e6};
  std::size_t differ = 0;
  for (std::uint64_t seed = 1; seed <= 3; ++seed) {
    testing::CopyTask a, b;
    auto la = make_learner({LearnerKind::kernel}, a.spec(), seed);
    auto lb = make_learner({LearnerKind::kernel}, b.spec(), seed);
    const LiveRunResult ra = run_live(a, *la, every, 15, seed);
    const LiveRunResult rb = run_live(b, *lb, held, 15, seed);
    (void)ra;
    (void)rb;
    for (double v : {0.1, 0.3, 0.5, 0.7, 0.9}) differ += la->best_action({v}) != lb->best_action({v});
  }
  EXPECT_GE(differ, 1u);
}

// The live bench trains the learner its lockstep column trains, ablations included: each run of
// the kernel learner with its local scale fixed (kernel-no-scale) is run_live's with
// make_learner's, and differs from the default's, whose scale is searched.
TEST(LivePerson, TheLiveBenchTrainsTheLearnerItsLockstepColumnTrains) {
  BenchConfig config = copy_config(1);
  config.learners = {{LearnerKind::kernel}, {LearnerKind::kernel, Ablation::scale}};
  config.runs = 4;
  config.cap = 60;
  const LiveBenchResult result = run_live_bench(config, LivePersonConfig{});
  const LivePairSummary* searched = result.find("copy", "kernel");
  const LivePairSummary* fixed = result.find("copy", learner_name({LearnerKind::kernel, Ablation::scale}));
  ASSERT_NE(searched, nullptr);
  ASSERT_NE(fixed, nullptr);
  std::size_t differ = 0;
  for (std::size_t run = 0; run < config.runs; ++run) {
    const std::uint64_t seed = config.base_seed + run;
    testing::CopyTask task;
    const auto learner = make_learner({LearnerKind::kernel, Ablation::scale}, task.spec(), seed);
    const LiveRunResult alone = run_live(task, *learner, LivePersonConfig{}, config.cap, seed);
    EXPECT_EQ(fixed->rewards[run], alone.rewards) << "run " << run;
    EXPECT_EQ(fixed->seconds[run], alone.seconds) << "run " << run;
    differ += searched->seconds[run] != fixed->seconds[run];
  }
  EXPECT_GE(differ, 1u);
}

// With no rule asked for, each learner runs with default_credit_rule's: the same run as with
// that rule named, and another than with the other rule.
TEST(LivePerson, EachLearnerHasItsDefaultCreditRule) {
  for (const LearnerKind kind : {LearnerKind::kernel, LearnerKind::fido}) {
    testing::CopyTask probe;
    const CreditRule mine = default_credit_rule(*make_learner({kind}, probe.spec(), 1));
    const CreditRule other = mine == CreditRule::scaled ? CreditRule::relative : CreditRule::scaled;
    LivePersonConfig unset, named, wrong;
    named.credit_rule = mine;
    wrong.credit_rule = other;
    std::size_t same = 0, differ = 0, probes = 0;
    for (std::uint64_t seed = 1; seed <= 3; ++seed) {
      std::vector<std::unique_ptr<Learner>> learners;
      for (const LivePersonConfig* person : {&unset, &named, &wrong}) {
        testing::CopyTask task;
        learners.push_back(make_learner({kind}, task.spec(), seed));
        (void)run_live(task, *learners.back(), *person, 15, seed);
      }
      for (double v : {0.1, 0.3, 0.5, 0.7, 0.9}) {
        ++probes;
        same += learners[0]->best_action({v}) == learners[1]->best_action({v});
        differ += learners[0]->best_action({v}) != learners[2]->best_action({v});
      }
    }
    EXPECT_EQ(same, probes) << credit_rule_name(mine);
    EXPECT_GE(differ, 1u) << credit_rule_name(mine);
  }
}

}  // namespace
}  // namespace fido::bench
