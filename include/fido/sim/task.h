// A benchmark task and its taskmaster (BENCHMARK.md): the simulated world a learner acts in, the
// reward it is given, and the solved predicate that tests the learner's greedy policy.
//
// A Task is deterministic from its seed. The benchmark protocol drives it as:
//   task.reset(seed_of_run);
//   for iteration = 1..cap:
//     a = learner.choose_action(task.observe());
//     r = task.step(a);                    // applies a; restarts the trial itself when it ends
//     learner.reward(r, task.observe());   // the state after the action
//     if (task.solved(learner)) -> iterations = iteration
// solved() evaluates only learner.best_action() (const) on scenarios drawn from a fixed evaluation
// seed of the task's own, so it changes neither the learner nor the task.
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "fido/learner.h"

namespace fido::sim {

struct TaskSpec {
  std::string name;
  std::size_t state_dims = 0;
  std::vector<double> action_min, action_max;
};

class Task {
 public:
  virtual ~Task() = default;
  virtual const TaskSpec& spec() const = 0;
  // Starts a new run: the world's random placements are drawn from `seed`.
  virtual void reset(std::uint64_t seed) = 0;
  // The learner's input now (spec().state_dims values).
  virtual std::vector<double> observe() const = 0;
  // Applies `action` (spec's box; out-of-box values are clamped) for one step and returns the
  // reward for it. When the trial ends, a new placement starts (the learner keeps learning).
  // Throws std::invalid_argument for a wrong action size or a non-finite value.
  virtual double step(std::span<const double> action) = 0;
  // BENCHMARK.md's solved predicate for this task, on the greedy policy.
  virtual bool solved(const Learner& learner) const = 0;
  // Trials completed since reset() (for reports).
  virtual std::uint64_t trials_completed() const = 0;
};

// "flash", "float", "drive", "line", "noisy-line". Throws std::invalid_argument for another name,
// listing the valid ones.
std::unique_ptr<Task> make_task(std::string_view name);
std::vector<std::string> task_names();

}  // namespace fido::sim
