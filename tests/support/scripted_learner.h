// A Learner whose greedy action is a fixed function of the state: a scripted perfect or useless
// policy for the simulator's solved predicates (tests/sim).
#pragma once

#include <functional>
#include <span>
#include <utility>
#include <vector>

#include "fido/learner.h"

namespace fido::testing {

class ScriptedLearner final : public Learner {
 public:
  using Policy = std::function<std::vector<double>(std::span<const double>)>;
  explicit ScriptedLearner(Policy policy) : policy_(std::move(policy)) {}
  std::vector<double> choose_action(std::span<const double> s) override { return policy_(s); }
  std::vector<double> best_action(std::span<const double> s) const override { return policy_(s); }
  void reward(double, std::span<const double>) override {}
  void reset() override {}
  LearnerStats stats() const override { return {}; }

 private:
  Policy policy_;
};

}  // namespace fido::testing
