// The wire-fitted moving least-squares interpolator (paper Eq. 4; Baird & Klopf 1993; Gaskett,
// Wettergreen & Zelinsky 1999).
//
// A set of n "wires" is stored column-wise in a (dims + 1) x n matrix: column i holds wire i's
// action a_i (rows 0..dims-1) and its value q_i (last row). The interpolated value of an action â is
//
//   Q(â) = Σ_i q_i / d_i  /  Σ_i 1 / d_i,   d_i = |â - a_i|^2 + c (q_max - q_i) + k.      (Eq. 4)
//
// c (smoothing) makes low-valued wires count less; k keeps d_i away from zero. Q is a weighted
// mean of the q_i, so it never exceeds q_max, and at the best wire's action it is q_max up to a
// term of order k: the greedy action is the best wire's action (Baird & Klopf's property).
#pragma once

#include <cstddef>

#include "fido/scalar.h"

namespace fido::rl {

class WireFitter {
 public:
  // Throws std::invalid_argument when smoothing < 0 or k <= 0 (or either is not finite).
  explicit WireFitter(double smoothing = 0.01, double k = 1e-4);

  double smoothing() const { return smoothing_; }
  double k() const { return k_; }

  // Eq. 4. `wires` is (dims + 1) x n with n >= 1; `action` has dims entries.
  Scalar value(const Eigen::Ref<const Vector>& action, const Eigen::Ref<const Matrix>& wires) const;

  // Eq. 4 and its exact partial derivatives with respect to every wire's action components and
  // q-value, written into `gradient` (resized to the shape of `wires`). The dependence of q_max on
  // the best wire is included, so the result is the true derivative wherever the best wire is
  // unique. Returns Q(action).
  Scalar value_and_gradient(const Eigen::Ref<const Vector>& action,
                            const Eigen::Ref<const Matrix>& wires, Matrix& gradient) const;

  // Index of the wire with the greatest q (the first one on ties).
  static std::size_t best_wire(const Eigen::Ref<const Matrix>& wires);

 private:
  Scalar smoothing_;
  Scalar k_;
};

}  // namespace fido::rl
