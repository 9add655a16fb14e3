#include "fido/bench/bench.h"

#include <algorithm>
#include <atomic>
#include <exception>
#include <mutex>
#include <stdexcept>
#include <thread>
#include <utility>

#include "fido/bench/run.h"
#include "fido/bench/statistics.h"

namespace fido::bench {
namespace {

// Where runs of one task × learner pair collect while the workers go.
struct PairAccumulator {
  std::string task;
  LearnerSpec spec;
  std::vector<std::optional<std::size_t>> iterations;  // by run index
  LatencyStats action, train;
  std::vector<std::optional<std::size_t>> pretraining;  // by run index; empty without pretraining
  std::vector<RetrainRun> retraining;  // by run index; empty without BenchConfig::retrain
};

// Work item w is run (w % runs) of pair (w / runs).
class BenchWorkers {
 public:
  BenchWorkers(const BenchConfig& config, std::vector<PairAccumulator>& pairs,
               const ProgressCallback& progress)
      : config_(config), pairs_(pairs), progress_(progress), total_(pairs.size() * config.runs) {}

  void run() {
    const std::size_t threads = std::min(config_.jobs, total_);
    std::vector<std::thread> workers;
    workers.reserve(threads);
    for (std::size_t t = 0; t < threads; ++t) workers.emplace_back([this] { work(); });
    for (auto& worker : workers) worker.join();
    if (error_) std::rethrow_exception(error_);
  }

 private:
  void work() {
    for (;;) {
      const std::size_t item = next_.fetch_add(1);
      if (item >= total_ || stop_.load()) return;
      try {
        run_item(item);
      } catch (...) {
        std::lock_guard lock(mutex_);
        if (!error_) error_ = std::current_exception();
        stop_.store(true);
        return;
      }
    }
  }

  void run_item(std::size_t item) {
    PairAccumulator& pair = pairs_[item / config_.runs];
    const std::size_t run_index = item % config_.runs;
    const std::uint64_t seed = config_.base_seed + run_index;
    std::unique_ptr<sim::Task> task = config_.make_task(pair.task);
    if (!task) throw std::runtime_error("run_bench: make_task returned no task for " + pair.task);
    std::unique_ptr<Learner> learner = make_learner(pair.spec, task->spec(), seed);
    RunResult result = run_one(*task, *learner, config_.cap, seed);
    std::optional<RetrainRun> retrain;
    if (config_.retrain) {
      std::unique_ptr<sim::Task> changed = config_.make_task(pair.task);
      if (!changed) {
        throw std::runtime_error("run_bench: make_task returned no task for " + pair.task);
      }
      retrain = retrain_after(result.iterations, *learner, std::move(changed), pair.spec,
                              config_.cap, seed);
    }

    std::lock_guard lock(mutex_);
    if (retrain) pair.retraining[run_index] = *retrain;
    pair.iterations[run_index] = result.iterations;
    if (result.pretrained) {
      pair.pretraining.resize(config_.runs);
      pair.pretraining[run_index] = result.pretraining_iterations;
    }
    pair.action.merge(result.action);
    pair.train.merge(result.train);
    ++done_;
    if (progress_) progress_(done_, total_);
  }

  const BenchConfig& config_;
  std::vector<PairAccumulator>& pairs_;
  const ProgressCallback& progress_;
  const std::size_t total_;
  std::atomic<std::size_t> next_{0};
  std::atomic<bool> stop_{false};
  std::mutex mutex_;  // guards pairs_' contents, done_, error_ and progress_ calls
  std::size_t done_ = 0;
  std::exception_ptr error_;
};

}  // namespace

void BenchConfig::validate() const {
  if (tasks.empty()) throw std::invalid_argument("BenchConfig: tasks is empty");
  if (learners.empty()) throw std::invalid_argument("BenchConfig: learners is empty");
  for (std::size_t i = 0; i < learners.size(); ++i) {
    try {
      check_spec(learners[i]);
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument(std::string("BenchConfig: ") + e.what());
    }
    for (std::size_t j = 0; j < i; ++j) {
      if (learners[i] == learners[j]) {
        throw std::invalid_argument("BenchConfig: learner " + learner_name(learners[i]) +
                                    " is listed twice");
      }
    }
  }
  if (runs == 0) throw std::invalid_argument("BenchConfig: runs must be > 0, got 0");
  if (cap == 0) throw std::invalid_argument("BenchConfig: cap must be > 0, got 0");
  if (jobs == 0) throw std::invalid_argument("BenchConfig: jobs must be > 0, got 0");
  if (!make_task) throw std::invalid_argument("BenchConfig: make_task is not set");
}

const sim::TaskSpec* BenchResult::spec(std::string_view task) const {
  for (std::size_t i = 0; i < tasks.size() && i < specs.size(); ++i) {
    if (tasks[i] == task) return &specs[i];
  }
  return nullptr;
}

const PairSummary* BenchResult::find(std::string_view task, std::string_view learner) const {
  for (const auto& summary : results) {
    if (summary.task == task && summary.learner == learner) return &summary;
  }
  return nullptr;
}

PairSummary summarize(std::string task, const LearnerSpec& spec,
                      std::vector<std::optional<std::size_t>> iterations, std::size_t cap,
                      const LatencyStats& action, const LatencyStats& train) {
  PairSummary s;
  s.task = std::move(task);
  s.spec = spec;
  s.learner = learner_name(spec);
  s.runs = iterations.size();
  s.solved = solved_count(iterations);
  s.median_iterations = iteration_quantile(iterations, 0.5);
  s.p90_iterations = iteration_quantile(iterations, 0.9);
  s.mean_action_us = action.mean_us();
  s.p99_action_us = action.quantile_us(0.99);
  s.mean_train_us = train.mean_us();
  s.p99_train_us = train.quantile_us(0.99);
  s.solved_share = solved_share_curve(iterations, cap);
  s.iterations = std::move(iterations);
  s.action = action;
  s.train = train;
  return s;
}

BenchResult run_bench(const BenchConfig& config, const ProgressCallback& progress) {
  config.validate();
  BenchResult result;
  result.base_seed = config.base_seed;
  result.runs = config.runs;
  result.cap = config.cap;
  result.tasks = config.tasks;
  result.learners = config.learners;
  std::vector<PairAccumulator> pairs;
  for (const auto& task : config.tasks) {
    const std::unique_ptr<sim::Task> instance = config.make_task(task);
    if (!instance) throw std::runtime_error("run_bench: make_task returned no task for " + task);
    result.specs.push_back(instance->spec());
    for (const auto& spec : config.learners) {
      pairs.push_back({task, spec, std::vector<std::optional<std::size_t>>(config.runs), {}, {},
                       {}, std::vector<RetrainRun>(config.retrain ? config.runs : 0)});
    }
  }
  BenchWorkers(config, pairs, progress).run();

  for (auto& pair : pairs) {
    result.results.push_back(summarize(std::move(pair.task), pair.spec,
                                       std::move(pair.iterations), config.cap, pair.action,
                                       pair.train));
    result.results.back().pretraining_iterations = std::move(pair.pretraining);
    if (config.retrain) {
      result.retraining.push_back(summarize_retraining(result.results.back().task, pair.spec,
                                                       std::move(pair.retraining)));
    }
  }
  return result;
}

}  // namespace fido::bench
