#include "rl/kernel/combined_kernel.h"

#include <cmath>

namespace fido::rl::kernel {

double polynomial(double dot, std::size_t degree) {
  const double base = 1.0 + dot;
  double p = 1.0;
  for (std::size_t i = 0; i < degree; ++i) p *= base;
  return p;
}

double kernel(const KernelShape& shape, const Hyperparameters& h, const double* x, const double* y) {
  double state_dot = 0, state_dist = 0;
  for (std::size_t i = 0; i < shape.state_dims; ++i) {
    state_dot += x[i] * y[i];
    state_dist += (x[i] - y[i]) * (x[i] - y[i]);
  }
  double action_dot = 0, action_dist = 0;
  for (std::size_t i = shape.state_dims; i < shape.input_dims(); ++i) {
    action_dot += x[i] * y[i];
    action_dist += (x[i] - y[i]) * (x[i] - y[i]);
  }
  double k = 0;
  if (shape.local_variance > 0 || h.shared_weight > 0) {
    const double state_part =
        shape.local_variance > 0
            ? shape.local_variance * h.local_scale * std::exp(-0.5 * state_dist / (h.state_length * h.state_length))
            : 0.0;
    k = (state_part + h.shared_weight) * std::exp(-0.5 * action_dist / (h.action_length * h.action_length));
  }
  if (h.linear_weight > 0) {
    const double p = polynomial(state_dot, h.state_degree);
    k += h.linear_weight * (p + (p - 1.0 + shape.pure_action_weight) * action_dot);
  }
  return k;
}

}  // namespace fido::rl::kernel
