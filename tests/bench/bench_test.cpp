// run_bench: seeds by run index, identical figures whatever the number of threads, progress and
// errors; and the learner factory.
#include "fido/bench/bench.h"

#include <gtest/gtest.h>

#include <atomic>
#include <stdexcept>
#include <string>
#include <vector>

#include "bench/fake_tasks.h"
#include "fido/bench/learners.h"

namespace {

using namespace fido::bench;
using fido::bench::testing::default_solve_at;
using fido::bench::testing::make_fake_task;

BenchConfig fake_config(std::size_t jobs) {
  BenchConfig c;
  c.tasks = {"copy", "scripted"};
  c.learners = {{LearnerKind::fido}, {LearnerKind::discrete}};
  c.runs = 10;
  c.base_seed = 3;
  c.cap = 40;
  c.jobs = jobs;
  c.make_task = make_fake_task;
  return c;
}

TEST(RunBench, RunRUsesBaseSeedPlusR) {
  BenchConfig c = fake_config(2);
  c.tasks = {"scripted"};
  const BenchResult r = run_bench(c);
  ASSERT_EQ(r.results.size(), 2u);
  for (const auto& s : r.results) {
    ASSERT_EQ(s.iterations.size(), c.runs);
    for (std::size_t run = 0; run < c.runs; ++run) {
      const std::size_t at = default_solve_at(c.base_seed + run);
      if (at == 0) {
        EXPECT_FALSE(s.iterations[run].has_value());
      } else {
        EXPECT_EQ(s.iterations[run], std::optional<std::size_t>(at)) << s.learner << " " << run;
      }
    }
  }
}

TEST(RunBench, FiguresAreIdenticalWhateverTheNumberOfThreads) {
  const BenchResult one = run_bench(fake_config(1));
  for (std::size_t jobs : {2u, 3u}) {
    const BenchResult many = run_bench(fake_config(jobs));
    ASSERT_EQ(one.results.size(), many.results.size());
    for (std::size_t i = 0; i < one.results.size(); ++i) {
      const auto& a = one.results[i];
      const auto& b = many.results[i];
      EXPECT_EQ(a.task, b.task);
      EXPECT_EQ(a.learner, b.learner);
      EXPECT_EQ(a.iterations, b.iterations) << a.task << "/" << a.learner << " jobs " << jobs;
      EXPECT_EQ(a.solved, b.solved);
      EXPECT_EQ(a.median_iterations, b.median_iterations);
      EXPECT_EQ(a.p90_iterations, b.p90_iterations);
      EXPECT_EQ(a.solved_share, b.solved_share);
      EXPECT_EQ(a.action.count(), b.action.count());
      EXPECT_EQ(a.train.count(), b.train.count());
    }
  }
}

TEST(RunBench, ResultsAreTaskMajorWithSummaries) {
  const BenchResult r = run_bench(fake_config(2));
  ASSERT_EQ(r.results.size(), 4u);
  EXPECT_EQ(r.results[0].task, "copy");
  EXPECT_EQ(r.results[0].learner, "fido");
  EXPECT_EQ(r.results[1].learner, "discrete");
  EXPECT_EQ(r.results[2].task, "scripted");
  const PairSummary* s = r.find("scripted", "fido");
  ASSERT_NE(s, nullptr);
  EXPECT_EQ(s->runs, 10u);
  // Seeds 3..12: 5 and 10 never solve.
  EXPECT_EQ(s->solved, 8u);
  EXPECT_GT(s->mean_action_us, 0.0);
  EXPECT_GE(s->p99_action_us, 0.0);
  EXPECT_GT(s->mean_train_us, 0.0);
  EXPECT_EQ(s->solved_share.size(), 40u);
  EXPECT_DOUBLE_EQ(s->solved_share.back(), 0.8);
  EXPECT_EQ(r.find("scripted", "nobody"), nullptr);
}

TEST(RunBench, ReportsProgressForEveryRun) {
  std::size_t calls = 0, last_done = 0, last_total = 0;
  bool increasing = true;
  run_bench(fake_config(2), [&](std::size_t done, std::size_t total) {
    ++calls;
    increasing = increasing && done == last_done + 1;
    last_done = done;
    last_total = total;
  });
  EXPECT_EQ(calls, 40u);
  EXPECT_TRUE(increasing);
  EXPECT_EQ(last_done, 40u);
  EXPECT_EQ(last_total, 40u);
}

TEST(RunBench, KeepsEachTasksSpecAndThePretrainingOfThoseThatHaveOne) {
  BenchConfig c = fake_config(2);
  c.tasks = {"scripted", "pretrained"};
  c.learners = {{LearnerKind::fido}};
  c.runs = 5;
  const BenchResult r = run_bench(c);
  ASSERT_EQ(r.specs.size(), 2u);
  EXPECT_EQ(r.specs[1].name, "pretrained");
  ASSERT_NE(r.spec("scripted"), nullptr);
  EXPECT_EQ(r.spec("nosuch"), nullptr);
  const PairSummary* plain = r.find("scripted", "fido");
  const PairSummary* pretrained = r.find("pretrained", "fido");
  ASSERT_NE(pretrained, nullptr);
  EXPECT_TRUE(plain->pretraining_iterations.empty());
  ASSERT_EQ(pretrained->pretraining_iterations.size(), 5u);
  for (const auto& it : pretrained->pretraining_iterations) {
    EXPECT_EQ(it, std::optional<std::size_t>(4));  // make_fake_task's PretrainedTask(4, 3)
  }
  EXPECT_EQ(pretrained->median_iterations, std::optional<std::size_t>(3));
}

TEST(RunBench, ATaskErrorStopsTheBenchAndIsRethrown) {
  BenchConfig c = fake_config(2);
  std::atomic<int> made{0};
  c.make_task = [&made](std::string_view name) -> std::unique_ptr<fido::sim::Task> {
    if (++made > 3) throw std::runtime_error("task broke");
    return make_fake_task(name);
  };
  EXPECT_THROW(run_bench(c), std::runtime_error);
}

TEST(RunBench, RejectsABadConfig) {
  BenchConfig c = fake_config(1);
  c.runs = 0;
  EXPECT_THROW(run_bench(c), std::invalid_argument);
  c = fake_config(1);
  c.jobs = 0;
  EXPECT_THROW(run_bench(c), std::invalid_argument);
  c = fake_config(1);
  c.learners = {{LearnerKind::fido}, {LearnerKind::fido}};
  EXPECT_THROW(run_bench(c), std::invalid_argument);
  c = fake_config(1);
  c.make_task = nullptr;
  EXPECT_THROW(run_bench(c), std::invalid_argument);
  c = fake_config(1);
  c.learners = {{LearnerKind::discrete, Ablation::replay}};  // discrete has no ablations
  EXPECT_THROW(run_bench(c), std::invalid_argument);
}

TEST(Learners, NamesAreStable) {
  EXPECT_EQ(learner_name({LearnerKind::fido}), "fido");
  EXPECT_EQ(learner_name({LearnerKind::discrete}), "discrete");
  EXPECT_EQ(learner_name({LearnerKind::fido, Ablation::replay}), "fido-no-replay");
  EXPECT_EQ(learner_name({LearnerKind::fido, Ablation::adadelta}), "fido-adadelta");
  EXPECT_EQ(all_ablations().size(), 5u);
}

TEST(Learners, TheTableOfKindsHasEveryKindOnceWithItsName) {
  const auto kinds = learner_kinds();
  ASSERT_EQ(kinds.size(), 3u);
  EXPECT_EQ(kinds[0].kind, LearnerKind::fido);
  EXPECT_EQ(kinds[0].name, "fido");
  EXPECT_EQ(kinds[1].kind, LearnerKind::discrete);
  EXPECT_EQ(kinds[1].name, "discrete");
  EXPECT_EQ(kinds[2].kind, LearnerKind::kernel);
  EXPECT_EQ(kinds[2].name, "kernel");
  for (const auto& info : kinds) {
    EXPECT_EQ(kind_name(info.kind), info.name);
    EXPECT_EQ(learner_name({info.kind}), info.name);
    EXPECT_FALSE(info.title.empty());
    for (Ablation a : info.ablations) {
      EXPECT_EQ(learner_name({info.kind, a}).rfind(std::string(info.name) + "-", 0), 0u);
    }
  }
}

TEST(Learners, AblationsBelongToTheirKind) {
  const auto fido = ablations_of(LearnerKind::fido);
  ASSERT_EQ(fido.size(), 5u);
  EXPECT_EQ(fido[0], Ablation::replay);
  EXPECT_EQ(fido[4], Ablation::adadelta);
  EXPECT_TRUE(ablations_of(LearnerKind::discrete).empty());
  EXPECT_EQ(all_ablations().data(), fido.data());
  const auto kernel = ablations_of(LearnerKind::kernel);
  ASSERT_EQ(kernel.size(), 9u);
  EXPECT_EQ(kernel[0], Ablation::local);
  EXPECT_EQ(kernel[5], Ablation::forgetting);
  EXPECT_EQ(kernel[6], Ablation::shared);
  EXPECT_EQ(kernel[7], Ablation::scale);
  EXPECT_EQ(kernel[8], Ablation::hold);
  EXPECT_NO_THROW(check_spec({LearnerKind::kernel, Ablation::optimism}));
  EXPECT_THROW(check_spec({LearnerKind::kernel, Ablation::replay}), std::invalid_argument);
  EXPECT_THROW(check_spec({LearnerKind::fido, Ablation::search}), std::invalid_argument);
  EXPECT_NO_THROW(check_spec({LearnerKind::fido, Ablation::temperature}));
  EXPECT_NO_THROW(check_spec({LearnerKind::discrete}));
  EXPECT_THROW(check_spec({LearnerKind::discrete, Ablation::temperature}),
               std::invalid_argument);
}

TEST(Learners, ParseTakesAllOneNameOrAListAndBothForOldScripts) {
  using Kinds = std::vector<LearnerKind>;
  const Kinds every = {LearnerKind::fido, LearnerKind::discrete, LearnerKind::kernel};
  const Kinds both = {LearnerKind::fido, LearnerKind::discrete};
  EXPECT_EQ(parse_learner_kinds("all"), every);
  EXPECT_EQ(parse_learner_kinds("kernel"), Kinds{LearnerKind::kernel});
  EXPECT_EQ(parse_learner_kinds("fido"), Kinds{LearnerKind::fido});
  EXPECT_EQ(parse_learner_kinds("discrete"), Kinds{LearnerKind::discrete});
  EXPECT_EQ(parse_learner_kinds("discrete,fido"),
            (Kinds{LearnerKind::discrete, LearnerKind::fido}));
  EXPECT_EQ(parse_learner_kinds("fido, discrete,fido"), both);  // repeats dropped
  EXPECT_EQ(parse_learner_kinds("both"), both);
  EXPECT_EQ(parse_learner_kinds("discrete,all"), every);
}

TEST(Learners, ParseRefusesAnUnknownOrEmptyNameListingTheValidOnes) {
  for (const char* bad : {"genius", "fido,genius", "", "fido,", ",discrete", "Fido"}) {
    try {
      parse_learner_kinds(bad);
      ADD_FAILURE() << "accepted '" << bad << "'";
    } catch (const std::invalid_argument& e) {
      const std::string message = e.what();
      EXPECT_NE(message.find("valid: all, fido, discrete, kernel, both"), std::string::npos) << message;
    }
  }
  try {
    parse_learner_kinds("fido,genius");
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("unknown learner 'genius'"), std::string::npos);
  }
}

TEST(Learners, EachAblationSwitchesOffOneMechanism) {
  const fido::sim::TaskSpec spec{"t", 3, {-1.0, 0.0}, {1.0, 2.0}, 1, {}};
  const fido::ControlSystemConfig base = fido_config(spec, Ablation::none, 9);
  EXPECT_EQ(base.state_dims, 3u);
  EXPECT_EQ(base.action_min, spec.action_min);
  EXPECT_EQ(base.action_max, spec.action_max);
  EXPECT_EQ(base.seed, 9u);
  EXPECT_TRUE(base.experience_replay);
  EXPECT_TRUE(base.adaptive_temperature);
  EXPECT_TRUE(base.architecture_search);
  EXPECT_TRUE(base.spread_initial_wires);
  EXPECT_FALSE(fido_config(spec, Ablation::replay, 9).experience_replay);
  EXPECT_FALSE(fido_config(spec, Ablation::temperature, 9).adaptive_temperature);
  EXPECT_FALSE(fido_config(spec, Ablation::architecture, 9).architecture_search);
  EXPECT_FALSE(fido_config(spec, Ablation::spread, 9).spread_initial_wires);
  const auto adadelta = fido_config(spec, Ablation::adadelta, 9);
  EXPECT_EQ(adadelta.trainer.kind, fido::nn::TrainerKind::adadelta);
  EXPECT_DOUBLE_EQ(adadelta.trainer.learning_rate, 1.0);
  EXPECT_TRUE(adadelta.experience_replay);
}

TEST(Learners, EachKernelAblationChangesItsOwnField) {
  const fido::sim::TaskSpec spec{"t", 3, {-1.0, 0.0}, {1.0, 2.0}, 1, {}};
  const fido::KernelQLearnerConfig base = kernel_config(spec, Ablation::none, 9);
  EXPECT_GT(base.shared_action_weights.size(), 1u);
  EXPECT_GT(base.local_variance_scales.size(), 1u);  // the local scale is searched by default
  const auto no_shared = kernel_config(spec, Ablation::shared, 9);
  EXPECT_EQ(no_shared.shared_action_weights, std::vector<double>{0.0});
  EXPECT_EQ(no_shared.local_variance_scales, base.local_variance_scales);
  const auto no_scale = kernel_config(spec, Ablation::scale, 9);
  EXPECT_EQ(no_scale.local_variance_scales, std::vector<double>{1.0});
  EXPECT_EQ(no_scale.shared_action_weights, base.shared_action_weights);
  EXPECT_EQ(no_scale.state_length_scales, base.state_length_scales);
  EXPECT_NO_THROW(no_scale.validate());
  EXPECT_EQ(kernel_config(spec, Ablation::search, 9).local_variance_scales, std::vector<double>{1.0});
  EXPECT_DOUBLE_EQ(kernel_config(spec, Ablation::optimism, 9).exploration, 0.0);
  EXPECT_EQ(kernel_config(spec, Ablation::forgetting, 9).change_window, 0u);
  EXPECT_GT(base.action_length_hold_points, 0u);  // the hold is on by default
  const auto no_hold = kernel_config(spec, Ablation::hold, 9);
  EXPECT_EQ(no_hold.action_length_hold_points, 0u);
  EXPECT_EQ(no_hold.action_length_scales, base.action_length_scales);
  EXPECT_NO_THROW(no_hold.validate());
}

TEST(Learners, DiscreteUsesAFiveLevelGrid) {
  const fido::sim::TaskSpec spec{"t", 2, {-1.0, 0.0}, {1.0, 2.0}, 1, {}};
  const auto c = discrete_config(spec, 4);
  EXPECT_EQ(c.actions.size(), 25u);
  EXPECT_EQ(c.state_dims, 2u);
  EXPECT_EQ(c.seed, 4u);
  EXPECT_THROW(make_learner({LearnerKind::discrete, Ablation::replay}, spec, 1),
               std::invalid_argument);
  EXPECT_NE(make_learner({LearnerKind::discrete}, spec, 1), nullptr);
  EXPECT_NE(make_learner({LearnerKind::fido, Ablation::spread}, spec, 1), nullptr);
  EXPECT_NE(discrete_settings_text().find("5 levels"), std::string::npos);
}

}  // namespace
