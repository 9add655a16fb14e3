// The kernel of fido::KernelQLearner (kernel_q_learner.h) over x = (s, u):
//   k(x, x') = (v lambda * exp(-|s - s'|^2 / (2 ls^2)) + w) * exp(-|u - u'|^2 / (2 la^2))
//            + c * (P + (P - 1 + rho) * u.u'),   P = (1 + s.s')^p.
// The first line is the local part: a response over the action that depends on the state (prior
// variance v lambda, lambda searched from the data by default, 1 when a config fixes it), plus one
// that every state shares (w, the shared action weight). w lets a handful of rewards in a few
// states teach the best action everywhere, when the task's best action does not depend on the
// state (hold still, drive straight) and the states move with every action.
// With rho = 1 the global part is c * P * (1 + u.u'), the product of a polynomial kernel on the
// state and a linear one on the action: Q linear in the action with slopes that are polynomials of
// the state. rho < 1 shrinks the prior variance of the slope that does not depend on the state,
// so that data explain a response by the state where they can.
#pragma once

#include <cstddef>

namespace fido::rl::kernel {

// The fixed part of the kernel: sizes and the weights that are not searched.
struct KernelShape {
  std::size_t state_dims = 0;
  std::size_t action_dims = 0;
  double local_variance = 1.0;      // v
  double pure_action_weight = 0.1;  // rho
  std::size_t input_dims() const { return state_dims + action_dims; }
};

// The searched part.
struct Hyperparameters {
  double state_length = 0.7;   // ls
  double action_length = 0.7;  // la
  double linear_weight = 0.1;  // c
  double noise_variance = 0.03;
  std::size_t state_degree = 2;  // p
  double shared_weight = 0;      // w
  double local_scale = 1.0;      // lambda: the local part's prior variance is v * lambda

  friend bool operator==(const Hyperparameters&, const Hyperparameters&) = default;
};

// (1 + dot)^degree.
double polynomial(double dot, std::size_t degree);

// k(x, x') for inputs laid out as [s..., u...] (shape.input_dims() values each).
double kernel(const KernelShape& shape, const Hyperparameters& h, const double* x, const double* y);

}  // namespace fido::rl::kernel
