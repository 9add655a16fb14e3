#include "fido/bench/retraining.h"

#include <stdexcept>
#include <utility>

#include "fido/bench/run.h"
#include "fido/bench/statistics.h"

namespace fido::bench {

std::vector<double> mirror_action(std::span<const double> action, const sim::TaskSpec& box) {
  std::vector<double> mirrored(action.begin(), action.end());
  if (action.size() != box.action_min.size() || action.size() != box.action_max.size()) {
    return mirrored;
  }
  for (std::size_t i = 0; i < mirrored.size(); ++i) {
    mirrored[i] = box.action_min[i] + box.action_max[i] - action[i];
  }
  return mirrored;
}

std::vector<double> MirroredPolicy::choose_action(std::span<const double>) {
  throw std::logic_error("MirroredPolicy: a view for solved predicates cannot explore");
}

std::vector<double> MirroredPolicy::best_action(std::span<const double> state) const {
  return mirror_action(learner_.best_action(state), box_);
}

void MirroredPolicy::reward(double, std::span<const double>) {
  throw std::logic_error("MirroredPolicy: a view for solved predicates cannot be trained");
}

void MirroredPolicy::reset() {
  throw std::logic_error("MirroredPolicy: a view for solved predicates cannot be reset");
}

MirroredTask::MirroredTask(std::unique_ptr<sim::Task> inner) : inner_(std::move(inner)) {
  if (!inner_) throw std::invalid_argument("MirroredTask: inner task is null");
  spec_ = inner_->spec();
  spec_.name += "-mirrored";
}

double MirroredTask::step(std::span<const double> action) {
  return inner_->step(mirror_action(action, inner_->spec()));
}

bool MirroredTask::solved(const Learner& learner) const {
  return inner_->solved(MirroredPolicy(learner, inner_->spec()));
}

std::unique_ptr<sim::Task> MirroredTask::pretraining_task() const {
  std::unique_ptr<sim::Task> first = inner_->pretraining_task();
  if (!first) return nullptr;
  return std::make_unique<MirroredTask>(std::move(first));
}

RetrainRun retrain_after(std::optional<std::size_t> first, Learner& trained,
                         std::unique_ptr<sim::Task> task, const LearnerSpec& spec,
                         std::size_t cap, std::uint64_t seed) {
  MirroredTask mirrored(std::move(task));
  RetrainRun run;
  run.first = first;
  if (first) {
    run.old_policy_passes = mirrored.solved(trained);
    run.again = continue_run(mirrored, trained, cap, seed).iterations;
  }
  const std::unique_ptr<Learner> fresh = make_learner(spec, mirrored.spec(), seed);
  run.fresh = run_one(mirrored, *fresh, cap, seed).iterations;
  return run;
}

RetrainSummary summarize_retraining(std::string task, const LearnerSpec& spec,
                                    std::vector<RetrainRun> runs) {
  RetrainSummary s;
  s.task = std::move(task);
  s.spec = spec;
  s.learner = learner_name(spec);
  s.runs = runs.size();
  std::vector<std::optional<std::size_t>> again, fresh;
  for (const RetrainRun& run : runs) {
    if (run.first) ++s.first_solved;
    if (run.first && run.old_policy_passes) ++s.old_policy_passes;
    // A run whose first solve failed has nothing to learn again: unsolved.
    again.push_back(run.first ? run.again : std::nullopt);
    fresh.push_back(run.fresh);
  }
  s.again_solved = solved_count(again);
  s.fresh_solved = solved_count(fresh);
  s.median_again = iteration_quantile(again, 0.5);
  s.median_fresh = iteration_quantile(fresh, 0.5);
  s.by_run = std::move(runs);
  return s;
}

}  // namespace fido::bench
