#include "fido/bench/run.h"

#include <chrono>
#include <memory>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace fido::bench {
namespace {

using Clock = std::chrono::steady_clock;

double microseconds_between(Clock::time_point start, Clock::time_point end) {
  return std::chrono::duration<double, std::micro>(end - start).count();
}

// The protocol's loop on `task` (reset with `seed` first); records the times in `result` when it
// is given (the counted phase) and returns the first iteration at which task.solved() held.
std::optional<std::size_t> train_until_solved(sim::Task& task, Learner& learner, std::size_t cap,
                                              std::uint64_t seed, RunResult* timed) {
  const std::size_t actions_per_reward = task.spec().actions_per_reward;
  if (actions_per_reward < 1) {
    throw std::invalid_argument("run_one: task " + task.spec().name +
                                " has actions_per_reward 0; it must be >= 1");
  }
  task.reset(seed);
  std::vector<double> state = task.observe();
  for (std::size_t iteration = 1; iteration <= cap; ++iteration) {
    double reward = 0.0;
    for (std::size_t k = 0; k < actions_per_reward; ++k) {
      const auto action_start = Clock::now();
      const std::vector<double> action = learner.choose_action(state);
      const auto action_end = Clock::now();
      if (timed != nullptr) timed->action.add(microseconds_between(action_start, action_end));
      reward = task.step(action);  // the taskmaster rewards the last action only
      state = task.observe();
    }

    const auto train_start = Clock::now();
    learner.reward(reward, state);
    const auto train_end = Clock::now();

    if (timed != nullptr) {
      timed->train.add(microseconds_between(train_start, train_end));
      timed->iterations_run = iteration;
    }
    if (task.solved(learner)) return iteration;
  }
  return std::nullopt;
}

}  // namespace

RunResult run_one(sim::Task& task, Learner& learner, std::size_t cap, std::uint64_t seed) {
  RunResult result;
  if (std::unique_ptr<sim::Task> first = task.pretraining_task()) {
    result.pretrained = true;
    result.pretraining_iterations = train_until_solved(*first, learner, cap, seed, nullptr);
  }
  result.iterations = train_until_solved(task, learner, cap, seed, &result);
  return result;
}

RunResult continue_run(sim::Task& task, Learner& learner, std::size_t cap, std::uint64_t seed) {
  RunResult result;
  result.iterations = train_until_solved(task, learner, cap, seed, &result);
  return result;
}

}  // namespace fido::bench
