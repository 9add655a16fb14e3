// The retraining scenario (docs/benchmark.md, "Retraining"): how fast a learner that has solved a
// task learns it again after the task changes, against a fresh learner on the changed task.
//
// The change is MirroredTask: the same world, with the meaning of every action dimension
// reflected inside the action box (a' = min + max - a), so that the policy that solved the task
// now does the opposite of what it should. For one run with seed s:
//   first: run_one(task, learner, cap, s), the protocol as for every other figure;
//   again: when first solved, continue_run(MirroredTask(task), the same learner, cap, s) — no
//          reset, the iterations counted from 1 again; when first did not, again is unsolved;
//   fresh: run_one(MirroredTask(task), a fresh learner with seed s, cap, s).
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "fido/bench/learners.h"
#include "fido/learner.h"
#include "fido/sim/task.h"

namespace fido::bench {

// a' = box min + box max - a, per dimension. An action whose size is not the box's is returned
// unchanged, so that the task it goes to refuses it with its own message.
std::vector<double> mirror_action(std::span<const double> action, const sim::TaskSpec& box);

// A view of a learner whose greedy policy is mirrored: best_action(s) = mirror_action of the
// learner's best_action(s) in `box`; stats() is the learner's. It is for solved predicates, which
// call only best_action(): choose_action(), reward() and reset() throw std::logic_error. It
// refers to `learner` and `box`, which must outlive it.
class MirroredPolicy final : public Learner {
 public:
  using Learner::best_action;
  using Learner::choose_action;
  using Learner::reward;

  MirroredPolicy(const Learner& learner, const sim::TaskSpec& box)
      : learner_(learner), box_(box) {}
  std::vector<double> choose_action(std::span<const double> state) override;
  std::vector<double> best_action(std::span<const double> state) const override;
  void reward(double reward, std::span<const double> new_state) override;
  void reset() override;
  LearnerStats stats() const override { return learner_.stats(); }

 private:
  const Learner& learner_;
  const sim::TaskSpec& box_;
};

// `inner` with its actions mirrored: step(a) is inner.step(mirror_action(a)), solved(learner) is
// inner.solved(MirroredPolicy(learner)); reset, observe and trials_completed are inner's. The
// spec is inner's with "-mirrored" appended to the name. A pretraining task is mirrored too.
// Throws std::invalid_argument for a null inner task.
class MirroredTask final : public sim::Task {
 public:
  explicit MirroredTask(std::unique_ptr<sim::Task> inner);

  const sim::TaskSpec& spec() const override { return spec_; }
  void reset(std::uint64_t seed) override { inner_->reset(seed); }
  std::vector<double> observe() const override { return inner_->observe(); }
  double step(std::span<const double> action) override;
  bool solved(const Learner& learner) const override;
  std::uint64_t trials_completed() const override { return inner_->trials_completed(); }
  std::unique_ptr<sim::Task> pretraining_task() const override;

  const sim::Task& inner() const { return *inner_; }

 private:
  std::unique_ptr<sim::Task> inner_;
  sim::TaskSpec spec_;
};

// One run of the scenario (iterations as RunResult's: nullopt is unsolved within the cap).
struct RetrainRun {
  std::optional<std::size_t> first;
  // The learner's greedy policy, as its first solve left it, already passed the mirrored task's
  // predicate (the mirror did not make the old policy wrong). false when first is unsolved.
  bool old_policy_passes = false;
  std::optional<std::size_t> again;
  std::optional<std::size_t> fresh;
};

// The again and fresh phases of one run, after the first phase: `first` is its result, `trained`
// the learner it trained (trained further here when first solved), `task` a new instance of the
// task (it is wrapped in a MirroredTask), `spec` the learner's kind for the fresh learner.
// Exceptions from the task or learners propagate.
RetrainRun retrain_after(std::optional<std::size_t> first, Learner& trained,
                         std::unique_ptr<sim::Task> task, const LearnerSpec& spec,
                         std::size_t cap, std::uint64_t seed);

// The scenario's figures for one task × learner pair.
struct RetrainSummary {
  std::string task;
  std::string learner;  // learner_name(spec)
  LearnerSpec spec;
  std::size_t runs = 0;
  std::size_t first_solved = 0;
  std::size_t old_policy_passes = 0;
  std::size_t again_solved = 0;
  std::size_t fresh_solved = 0;
  std::optional<std::size_t> median_again;  // nullopt when more than half are unsolved
  std::optional<std::size_t> median_fresh;
  std::vector<RetrainRun> by_run;  // by run index
};

RetrainSummary summarize_retraining(std::string task, const LearnerSpec& spec,
                                    std::vector<RetrainRun> runs);

}  // namespace fido::bench
