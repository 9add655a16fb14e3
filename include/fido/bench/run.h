// One benchmark run (docs/benchmark.md, "Protocol"): a fresh learner trained by a task's taskmaster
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
  LatencyStats action;             // wall time of each choose_action() (counted phase)
  LatencyStats train;              // wall time of each reward() (counted phase)
  // Tasks with a pretraining_task(): the learner was first trained on it, and solved it after
  // this many reward iterations (nullopt: not within the cap).
  bool pretrained = false;
  std::optional<std::size_t> pretraining_iterations;
};

// Runs the protocol (include/fido/sim/task.h): when the task has a pretraining_task(), the
// learner is first trained on that task by the same loop, with the same seed and cap, uncounted
// and untimed. Then task.reset(seed), and for iteration = 1..cap: spec().actions_per_reward times
// choose_action(state) and step(action), then reward(r of the last action, state after it), and
// stop as soon as task.solved(learner) holds. The state after an action is the state the next
// choose_action() gets. Only choose_action() and reward() are timed (std::chrono::steady_clock);
// observe(), step() and solved() are not. `learner` should be freshly constructed (run_one does
// not reset it). Throws std::invalid_argument for a task with actions_per_reward 0; exceptions
// from the task or learner propagate.
RunResult run_one(sim::Task& task, Learner& learner, std::size_t cap, std::uint64_t seed);

// run_one's counted phase for a learner that is not fresh (the retraining scenario): no
// pretraining, whatever the task has; task.reset(seed), then the same loop, timed, with the
// iterations counted from 1. The learner goes on from where it is. Throws as run_one does.
RunResult continue_run(sim::Task& task, Learner& learner, std::size_t cap, std::uint64_t seed);

}  // namespace fido::bench
