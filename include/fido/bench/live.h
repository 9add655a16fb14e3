// The simulated person who rewards late (`fido bench --person live`, docs/live-training.md): the
// learner acts at a fixed control rate without waiting, and a person watching gives, every
// interval ± jitter seconds, the task's own reward of the action taken d seconds before, d uniform
// in [delay_min, delay_max]. Each reward goes through fido::DelayedCredit into the learner's
// learn(); the solved predicate is evaluated after every reward, as in the lockstep protocol.
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "fido/bench/bench.h"
#include "fido/delayed_credit.h"
#include "fido/learner.h"
#include "fido/live_explorer.h"
#include "fido/sim/task.h"

namespace fido::bench {

struct LivePersonConfig {
  double rate = 10.0;            // control steps per second, > 0
  double interval = 1.0;         // seconds between two rewards, on average, > 0
  double interval_jitter = 0.3;  // ± seconds, uniform; in [0, interval)
  double delay_min = 0.3;        // seconds between the rated action and its reward, >= 0
  double delay_max = 0.9;        // > delay_min
  DelayedCreditConfig credit;    // the learner's side: the window (its rule: credit_rule below)
  // The credit rule; nullopt: default_credit_rule's choice for the learner. It sets credit.rule
  // for each run.
  std::optional<CreditRule> credit_rule;
  // How the learner explores (fido::LiveExplorer); nullopt: default_live_explorer's choice.
  std::optional<LiveExplorerConfig> explore;
  // Throws std::invalid_argument naming the bad field.
  void validate() const;
};

struct LiveRunResult {
  // The first reward (1-based) after which task.solved() held; nullopt: not within the cap.
  std::optional<std::size_t> rewards;
  std::optional<double> seconds;   // simulated seconds at that reward
  std::size_t rewards_run = 0;     // rewards given (= rewards, or the cap)
  std::size_t steps = 0;           // control steps taken
  std::size_t learn_calls = 0;     // transitions the rewards reached, together
  std::vector<double> intervals;   // seconds between consecutive rewards, in order
  std::vector<double> delays;      // each reward's d, in order
  bool pretrained = false;
  std::optional<std::size_t> pretraining_rewards;
};

// One run with the live person: like run_one (run.h), with pretraining (by the same live loop,
// uncounted) for a task that has one, then task.reset(seed) and up to `cap` rewards. The person's
// draws come from their own generator seeded from `seed`, so a run is the same for a seed. Throws
// std::invalid_argument for a bad config or a learner without learn() (only ControlSystem and
// KernelQLearner have it).
LiveRunResult run_live(sim::Task& task, Learner& learner, const LivePersonConfig& person,
                       std::size_t cap, std::uint64_t seed);

// One task × learner pair, with the same seeds in lockstep (run_one) beside.
struct LivePairSummary {
  std::string task;
  std::string learner;
  std::size_t runs = 0;
  std::size_t solved = 0;
  std::optional<std::size_t> median_rewards, p90_rewards;  // nullopt: too many unsolved
  std::optional<double> median_seconds;                    // over all runs, unsolved = +inf
  double mean_learn_calls_per_reward = 0.0;
  std::size_t lockstep_solved = 0;
  std::optional<std::size_t> lockstep_median;  // rewards (reward iterations)
  std::vector<std::optional<std::size_t>> rewards;  // per run
  std::vector<std::optional<double>> seconds;       // per run
  std::vector<std::optional<std::size_t>> lockstep;  // per run
};

struct LiveBenchResult {
  std::uint64_t base_seed = 1;
  std::size_t runs = 0, cap = 0;
  LivePersonConfig person;
  std::vector<LivePairSummary> results;  // task-major, as run_bench's
  const LivePairSummary* find(std::string_view task, std::string_view learner) const;
};

// The benchmark with the live person: every task × learner of `config` (which must not ask for
// retrain, and whose learners must have learn(): fido and kernel kinds), run r with seed
// base_seed + r in both modes. Figures are the same whatever config.jobs is. Throws
// std::invalid_argument for a bad config.
LiveBenchResult run_live_bench(const BenchConfig& config, const LivePersonConfig& person,
                               const ProgressCallback& progress = {});

std::string live_report_text(const LiveBenchResult& result);
std::string live_bench_json(const LiveBenchResult& result);

}  // namespace fido::bench
