// The learners that the typed suites (the Learner contract, persistence) run over, and what each
// suite needs to know about each: a small config, and what a valid action is.
//
// Adding a learner L: a LearnerTraits<L> specialization below, and L in AllLearners.
#pragma once

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <string>
#include <vector>

#include "fido/control_system.h"
#include "fido/discrete_q_learner.h"
#include "fido/kernel_q_learner.h"

namespace fido::testing {

template <class L>
struct LearnerTraits;

// Every learner's small config has 2 state dimensions and 2 action dimensions (or discrete actions
// of 2 dimensions) and the given seed; the suites change its memory through set_memory() (replay
// capacity, or the kernel learner's memory) and set_replay() (experience replay on or off, where
// the learner has it). kHasNetwork: the learner's stats() report hidden neurons.
inline constexpr std::size_t kStateDims = 2;

template <>
struct LearnerTraits<ControlSystem> {
  static constexpr const char* kName = "ControlSystem";
  static constexpr bool kHasNetwork = true;
  static void set_memory(ControlSystemConfig& c, std::size_t points) { c.replay_capacity = points; }
  static void set_replay(ControlSystemConfig& c, bool on) { c.experience_replay = on; }
  static ControlSystemConfig config(std::uint64_t seed) {
    ControlSystemConfig c;
    c.state_dims = kStateDims;
    c.action_min = {-1.0, 0.0};
    c.action_max = {1.0, 5.0};
    c.seed = seed;
    return c;
  }
  // Inside the learner's own box.
  static bool valid_action(const ControlSystem& l, const std::vector<double>& a) {
    const ControlSystemConfig& c = l.config();
    if (a.size() != c.action_min.size()) return false;
    for (std::size_t d = 0; d < a.size(); ++d) {
      if (!(a[d] >= c.action_min[d] && a[d] <= c.action_max[d])) return false;
    }
    return true;
  }
};

template <>
struct LearnerTraits<DiscreteQLearner> {
  static constexpr const char* kName = "DiscreteQLearner";
  static constexpr bool kHasNetwork = true;
  static void set_memory(DiscreteQLearnerConfig& c, std::size_t points) { c.replay_capacity = points; }
  static void set_replay(DiscreteQLearnerConfig& c, bool on) { c.experience_replay = on; }
  static DiscreteQLearnerConfig config(std::uint64_t seed) {
    DiscreteQLearnerConfig c;
    c.state_dims = kStateDims;
    c.actions = action_grid(std::vector<double>{-1.0, 0.0}, std::vector<double>{1.0, 5.0}, 3);
    c.seed = seed;
    return c;
  }
  // One of the learner's own actions.
  static bool valid_action(const DiscreteQLearner& l, const std::vector<double>& a) {
    const auto& set = l.config().actions;
    return std::find(set.begin(), set.end(), a) != set.end();
  }
};

template <>
struct LearnerTraits<KernelQLearner> {
  static constexpr const char* kName = "KernelQLearner";
  static constexpr bool kHasNetwork = false;
  // A memory that fills to `points` and stays full: the suites that count its filling feed random
  // rewards, on which the change detector may fire (whether it does within 60 rewards depends on
  // the last bits of the platform's arithmetic) and keep only the points since the change.
  static void set_memory(KernelQLearnerConfig& c, std::size_t points) {
    c.memory_capacity = points;
    c.change_window = 0;
  }
  static void set_replay(KernelQLearnerConfig&, bool) {}  // its memory is its model
  static KernelQLearnerConfig config(std::uint64_t seed) {
    KernelQLearnerConfig c;
    c.state_dims = kStateDims;
    c.action_min = {-1.0, 0.0};
    c.action_max = {1.0, 5.0};
    c.seed = seed;
    return c;
  }
  static bool valid_action(const KernelQLearner& l, const std::vector<double>& a) {
    const KernelQLearnerConfig& c = l.config();
    if (a.size() != c.action_min.size()) return false;
    for (std::size_t d = 0; d < a.size(); ++d) {
      if (!(a[d] >= c.action_min[d] && a[d] <= c.action_max[d])) return false;
    }
    return true;
  }
};

using AllLearners = ::testing::Types<ControlSystem, DiscreteQLearner, KernelQLearner>;

// Names the typed tests after the learner: Persistence/ControlSystem.RoundTrip...
struct LearnerNames {
  template <class L>
  static std::string GetName(int) {
    return LearnerTraits<L>::kName;
  }
};

}  // namespace fido::testing
