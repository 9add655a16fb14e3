#include "fido/bench/run.h"

#include <chrono>
#include <utility>
#include <vector>

namespace fido::bench {
namespace {

using Clock = std::chrono::steady_clock;

double microseconds_between(Clock::time_point start, Clock::time_point end) {
  return std::chrono::duration<double, std::micro>(end - start).count();
}

}  // namespace

RunResult run_one(sim::Task& task, Learner& learner, std::size_t cap, std::uint64_t seed) {
  RunResult result;
  task.reset(seed);
  std::vector<double> state = task.observe();
  for (std::size_t iteration = 1; iteration <= cap; ++iteration) {
    const auto action_start = Clock::now();
    const std::vector<double> action = learner.choose_action(state);
    const auto action_end = Clock::now();

    const double reward = task.step(action);
    std::vector<double> next_state = task.observe();

    const auto train_start = Clock::now();
    learner.reward(reward, next_state);
    const auto train_end = Clock::now();

    result.action.add(microseconds_between(action_start, action_end));
    result.train.add(microseconds_between(train_start, train_end));
    result.iterations_run = iteration;
    state = std::move(next_state);
    if (task.solved(learner)) {
      result.iterations = iteration;
      break;
    }
  }
  return result;
}

}  // namespace fido::bench
