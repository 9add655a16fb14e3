// Gradient-descent trainers for a Network's parameters: SGD (with optional momentum), Adadelta
// (Zeiler 2012, the paper's choice, §3.1) and Adam (Kingma & Ba 2015).
//
// A Trainer keeps per-parameter state shaped like the network (Parameters). When the architecture
// changes, apply the same shape edit to that state with reshape() so each weight keeps its history.
#pragma once

#include <cstdint>
#include <functional>

#include "fido/nn/parameters.h"

namespace fido::nn {

enum class TrainerKind : std::uint8_t { sgd = 0, adadelta = 1, adam = 2 };

struct TrainerConfig {
  TrainerKind kind = TrainerKind::adadelta;
  // SGD: the step size. Adadelta: a multiplier on Zeiler's unit-free step (1 = the paper's rule).
  // Adam: the step size.
  double learning_rate = 1.0;
  double momentum = 0.0;  // SGD only, in [0, 1)
  double rho = 0.95;      // Adadelta decay of both running averages, in (0, 1)
  double epsilon = 1e-6;  // Adadelta / Adam conditioning constant, > 0
  double beta1 = 0.9;     // Adam first-moment decay, in [0, 1)
  double beta2 = 0.999;   // Adam second-moment decay, in [0, 1)

  // Throws std::invalid_argument naming the field and the bad value.
  void validate() const;
};

class Trainer {
 public:
  Trainer() = default;
  explicit Trainer(TrainerConfig config);

  // One descent step: params -= step(gradient). The state is sized to `params` on first use.
  // When `applied` is non-null it receives the change made to each parameter (same shape), which
  // the pruning statistics of Eq. 10 need.
  void step(Parameters& params, const Parameters& gradient, Parameters* applied = nullptr);

  // Applies a shape edit (e.g. insert_hidden_neuron) to every piece of state.
  void reshape(const std::function<void(Parameters&)>& edit);

  // Forgets the history (keeps the config).
  void reset();

  const TrainerConfig& config() const { return config_; }

  // State, exposed for persistence. Meaning by kind: SGD: first = velocity. Adadelta: first =
  // E[g^2], second = E[dx^2]. Adam: first = m, second = v, steps = t.
  Parameters& first_state() { return first_; }
  Parameters& second_state() { return second_; }
  const Parameters& first_state() const { return first_; }
  const Parameters& second_state() const { return second_; }
  std::uint64_t steps() const { return steps_; }
  void set_steps(std::uint64_t steps) { steps_ = steps; }

 private:
  void ensure_state(const Parameters& params);

  TrainerConfig config_;
  Parameters first_;
  Parameters second_;
  Parameters scratch_;  // the step, when the caller does not ask for it
  std::uint64_t steps_ = 0;
};

}  // namespace fido::nn
