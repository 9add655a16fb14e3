// The benchmark: every task × learner pair, `runs` independent seeded runs each, spread over
// worker threads, summarised per pair (docs/benchmark.md).
//
// Run r of every pair uses seed_of_run = base_seed + r for both the task and the learner, and
// results are gathered by index, so every figure except the times is the same whatever `jobs` is.
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "fido/bench/latency_stats.h"
#include "fido/bench/learners.h"
#include "fido/bench/retraining.h"
#include "fido/sim/task.h"

namespace fido::bench {

// Makes a fresh task by name (the CLI passes fido::sim::make_task; tests pass fakes). It is
// called from worker threads, once per run, so it must be safe to call concurrently.
using TaskFactory = std::function<std::unique_ptr<sim::Task>(std::string_view name)>;

struct BenchConfig {
  std::vector<std::string> tasks;     // names for make_task, in table order
  std::vector<LearnerSpec> learners;  // in table order
  std::size_t runs = 400;             // per task × learner
  std::uint64_t base_seed = 1;
  std::size_t cap = 500;   // reward iterations per run
  std::size_t jobs = 1;    // worker threads
  TaskFactory make_task;
  // Also run the retraining scenario (retraining.h) for every pair, in the same run: after the
  // first phase, each run's learner is trained again on the mirrored task, and a fresh one too.
  // The first-phase figures are the same with or without it.
  bool retrain = false;

  // Throws std::invalid_argument naming the bad field: empty tasks or learners, duplicate
  // learners, an ablation its learner kind does not have, runs, cap or jobs of 0, no make_task.
  void validate() const;
};

// The figures of one task × learner pair.
struct PairSummary {
  std::string task;
  std::string learner;  // learner_name(spec)
  LearnerSpec spec;
  std::size_t runs = 0;
  std::size_t solved = 0;
  std::optional<std::size_t> median_iterations;  // nullopt when more than half are unsolved
  std::optional<std::size_t> p90_iterations;     // nullopt when more than 10 % are unsolved
  double mean_action_us = 0.0, p99_action_us = 0.0;
  double mean_train_us = 0.0, p99_train_us = 0.0;
  std::vector<std::optional<std::size_t>> iterations;  // per run, by run index
  std::vector<double> solved_share;  // [i - 1]: share of runs solved by iteration i (i = 1..cap)
  LatencyStats action, train;        // all runs' calls together
  // Tasks with a pretraining_task() (sim/task.h): per run, the reward iterations the learner took
  // to solve it first (nullopt: not within the cap). Empty for other tasks.
  std::vector<std::optional<std::size_t>> pretraining_iterations;
};

struct BenchResult {
  std::uint64_t base_seed = 1;
  std::size_t runs = 0;
  std::size_t cap = 0;
  std::vector<std::string> tasks;     // as configured
  std::vector<sim::TaskSpec> specs;   // each task's spec, in the order of tasks
  std::vector<LearnerSpec> learners;  // as configured
  std::vector<PairSummary> results;   // task-major: for each task, each learner
  // With BenchConfig::retrain, the scenario's figures in the order of results; empty otherwise.
  std::vector<RetrainSummary> retraining;

  // nullptr when the pair was not run.
  const PairSummary* find(std::string_view task, std::string_view learner) const;
  // nullptr when the task was not run.
  const sim::TaskSpec* spec(std::string_view task) const;
};

// Called after each finished run with the runs done so far and the total, from worker threads but
// never concurrently.
using ProgressCallback = std::function<void(std::size_t done, std::size_t total)>;

// Runs the benchmark. Throws std::invalid_argument for a bad config; an exception from a task or
// learner stops the remaining runs and is rethrown here.
BenchResult run_bench(const BenchConfig& config, const ProgressCallback& progress = {});

// Summarises one pair's runs (exposed for tests).
PairSummary summarize(std::string task, const LearnerSpec& spec,
                      std::vector<std::optional<std::size_t>> iterations, std::size_t cap,
                      const LatencyStats& action, const LatencyStats& train);

}  // namespace fido::bench
