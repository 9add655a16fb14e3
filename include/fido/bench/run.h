// One benchmark run (BENCHMARK.md, "Protocol"): a fresh learner trained by a task's taskmaster
// until the task's solved predicate holds or the cap of reward iterations is reached.
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>

#include "fido/bench/latency_stats.h"
#include "fido/learner.h"
#include "fido/sim/task.h"

namespace fido::bench {

struct RunResult {
  // The first reward iteration (1-based) after which task.solved() held; nullopt when it never
  // held within the cap (an unsolved run).
  std::optional<std::size_t> iterations;
  std::size_t iterations_run = 0;  // reward iterations executed (= iterations, or the cap)
  LatencyStats action;             // wall time of each choose_action()
  LatencyStats train;              // wall time of each reward()
};

// Runs the protocol: task.reset(seed); then for iteration = 1..cap: choose_action(state),
// step(action), reward(r, state after the action), and stop as soon as task.solved(learner)
// holds. The state after an action is the state the next choose_action() gets. Only
// choose_action() and reward() are timed (std::chrono::steady_clock); observe(), step() and
// solved() are not. `learner` should be freshly constructed (run_one does not reset it).
// Exceptions from the task or learner propagate.
RunResult run_one(sim::Task& task, Learner& learner, std::size_t cap, std::uint64_t seed);

}  // namespace fido::bench
