// The state behind fido::DiscreteQLearner (internal).
#pragma once

#include <cstdint>

#include "fido/discrete_q_learner.h"
#include "fido/nn/network.h"
#include "fido/nn/trainer.h"
#include "rl/replay_memory.h"

namespace fido {

struct DiscreteQLearner::Impl {
  explicit Impl(DiscreteQLearnerConfig config);

  DiscreteQLearnerConfig config;
  Rng rng;
  nn::Network net;
  nn::Trainer trainer;
  rl::ReplayMemory replay;  // the "action" column holds the action index
  std::uint64_t rewards = 0;
  bool pending = false;
  Vector pending_state;
  std::size_t pending_action = 0;
  double last_error = 0;  // squared TD error of the last update, shown as uncertainty

  // Scratch.
  Vector state_buffer, next_state_buffer, output_gradient, index_buffer;
  nn::Network::Workspace ws, ws_next;
  mutable nn::Network::Workspace query_workspace;
  mutable Vector query_state;
  nn::Parameters gradient;

  void load_state(std::span<const double> state, Vector& into, const char* what) const;
  std::size_t explore(const Vector& q);
  double update(const Eigen::Ref<const Vector>& state, std::size_t action, Scalar reward,
                const Eigen::Ref<const Vector>& next_state);
};

}  // namespace fido
