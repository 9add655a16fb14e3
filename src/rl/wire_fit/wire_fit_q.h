// Wire-fitted Q-learning (paper §3.1): a network maps a state to n wires, the wire fitter
// interpolates them into Q(s, a), and one update applies Eq. 3 → Eq. 6 → the trainer.
//
// Actions here are normalised to [-1, 1] per dimension. The network's output for wire i is the
// column i of a (dims + 1) x n matrix: the action, then q. The model also records what the
// pruning estimate of Eq. 10 needs (Σ_b ∂E/∂w · Δw(b), and the weights at the start of the
// recording period).
#pragma once

#include <cstddef>
#include <functional>
#include <vector>

#include "fido/nn/network.h"
#include "fido/nn/trainer.h"
#include "fido/rl/wire_fitting.h"
#include "fido/rng.h"

namespace fido::rl {

struct QUpdateConfig {
  Scalar learning_rate = Scalar(0.95);  // α, Eq. 3
  Scalar discount = Scalar(0.2);       // γ, Eq. 3
  std::size_t wire_steps = 8;   // gradient steps on Eq. 6
  Scalar wire_step_size = 0.5;         // for the q row
  Scalar wire_action_step_size = 0.5;  // for the action rows
  std::size_t network_steps = 2;
};

struct ModelShape {
  std::size_t state_dims = 1;
  std::size_t action_dims = 1;
  std::size_t wires = 4;
  std::vector<std::size_t> hidden = {12};
  nn::Activation hidden_activation = nn::Activation::tanh;
};

class WireFitQ {
 public:
  WireFitQ() = default;
  WireFitQ(const ModelShape& shape, const nn::TrainerConfig& trainer, const WireFitter& fitter,
           const QUpdateConfig& update, bool spread_initial_wires, Rng& rng);

  // The wires for `state`, as a view into `ws` (valid until its next use).
  Eigen::Map<const Matrix> wires(const Eigen::Ref<const Vector>& state,
                                 nn::Network::Workspace& ws) const;
  // max_i q_i(state): the greatest interpolated value (Baird & Klopf).
  Scalar max_q(const Eigen::Ref<const Vector>& state, nn::Network::Workspace& ws) const;

  // One Q-learning update for an experience. Returns the mean squared change of the wires
  // (the paper's uncertainty sample, §3.2), or NaN when the update was skipped because the model
  // or the target is not finite (the model is then left as it was).
  double update(const Eigen::Ref<const Vector>& state, const Eigen::Ref<const Vector>& action,
                Scalar reward, const Eigen::Ref<const Vector>& next_state);

  // Squared temporal-difference error of the experience under the current model (γ and the full
  // target, α = 1): the J of the architecture search. Uses the caller's workspace.
  double squared_error(const Eigen::Ref<const Vector>& state, const Eigen::Ref<const Vector>& action,
                       Scalar reward, const Eigen::Ref<const Vector>& next_state,
                       nn::Network::Workspace& ws) const;

  // --- architecture edits (each keeps the trainer state and the pruning statistics aligned) ---
  void add_neurons(std::size_t layer, std::size_t count, Rng& rng);
  void prune_neurons(std::size_t layer, std::size_t count);  // least sensitive first (Eq. 10)
  void add_wires(std::size_t count, Rng& rng);
  // Removes the wires whose q output bias (the state-independent part of q) is lowest.
  void remove_wires(std::size_t count);
  // Per-neuron sensitivity of hidden layer `layer` by Eq. 10, summed over its weights.
  Vector neuron_sensitivity(std::size_t layer) const;
  // Starts a new recording period for Eq. 10.
  void restart_sensitivity();

  std::size_t wire_count() const { return net_.outputs() / (action_dims_ + 1); }
  std::size_t action_dims() const { return action_dims_; }
  std::size_t state_dims() const { return net_.inputs(); }
  std::size_t hidden_width() const { return net_.hidden_layers() > 0 ? net_.hidden_width(0) : 0; }

  nn::Network& network() { return net_; }
  const nn::Network& network() const { return net_; }
  nn::Trainer& trainer() { return trainer_; }
  const nn::Trainer& trainer() const { return trainer_; }
  const WireFitter& fitter() const { return fitter_; }
  const QUpdateConfig& update_config() const { return update_; }
  nn::Parameters& sensitivity_sum() { return sensitivity_sum_; }
  nn::Parameters& period_start() { return period_start_; }
  const nn::Parameters& sensitivity_sum() const { return sensitivity_sum_; }
  const nn::Parameters& period_start() const { return period_start_; }

 private:
  // Eq. 6: gradient descent on (target - Q(a))² over the wires, starting from `wires`.
  void descend_wires(const Eigen::Ref<const Vector>& action, Scalar target, Matrix& wires);
  // Trains the network at `state` toward `target_wires` (flattened outputs). `state_forwarded`:
  // ws_ already holds the forward pass of `state` under the current weights.
  void fit_network(const Eigen::Ref<const Vector>& state, const Matrix& target_wires,
                   bool state_forwarded);
  void edit_shapes(const std::function<void(nn::Parameters&)>& edit);

  nn::Network net_;
  nn::Trainer trainer_;
  WireFitter fitter_;
  QUpdateConfig update_;
  std::size_t action_dims_ = 1;

  // Eq. 10 statistics, shaped like the network.
  nn::Parameters sensitivity_sum_;
  nn::Parameters period_start_;

  // Scratch, reused across calls.
  nn::Network::Workspace ws_, ws_next_;
  nn::Parameters gradient_, applied_;
  Matrix old_wires_, new_wires_, wire_gradient_;
  Vector output_gradient_;
};

}  // namespace fido::rl
