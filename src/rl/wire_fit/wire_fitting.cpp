#include "fido/rl/wire_fitting.h"

#include <cmath>
#include <stdexcept>
#include <string>

#include "fido/assert.h"

namespace fido::rl {

WireFitter::WireFitter(double smoothing, double k)
    : smoothing_(static_cast<Scalar>(smoothing)), k_(static_cast<Scalar>(k)) {
  if (!std::isfinite(smoothing) || smoothing < 0) {
    throw std::invalid_argument("WireFitter: smoothing = " + std::to_string(smoothing) +
                                ": must be >= 0");
  }
  if (!std::isfinite(k) || k <= 0) {
    throw std::invalid_argument("WireFitter: k = " + std::to_string(k) + ": must be > 0");
  }
}

std::size_t WireFitter::best_wire(const Eigen::Ref<const Matrix>& wires) {
  FIDO_ASSERT(wires.cols() > 0);
  Eigen::Index best = 0;
  wires.row(wires.rows() - 1).maxCoeff(&best);
  return static_cast<std::size_t>(best);
}

Scalar WireFitter::value(const Eigen::Ref<const Vector>& action,
                         const Eigen::Ref<const Matrix>& wires) const {
  const Eigen::Index dims = wires.rows() - 1;
  FIDO_ASSERT(action.size() == dims && wires.cols() > 0);
  const Scalar q_max = wires.row(dims).maxCoeff();
  Scalar weighted = 0, total = 0;
  for (Eigen::Index i = 0; i < wires.cols(); ++i) {
    const Scalar q = wires(dims, i);
    const Scalar d =
        (action - wires.col(i).head(dims)).squaredNorm() + smoothing_ * (q_max - q) + k_;
    weighted += q / d;
    total += Scalar(1) / d;
  }
  return weighted / total;
}

// With N = Σ q_i/d_i, D = Σ 1/d_i and Q = N/D:
//   ∂Q/∂d_i = (Q - q_i) / (D d_i²)
//   ∂d_i/∂a_i = -2 (â - a_i)                  → ∂Q/∂a_i = 2 (q_i - Q)(â - a_i) / (D d_i²)
//   ∂d_i/∂q_j = c (δ_jm - δ_ij), m = argmax q  → ∂Q/∂q_j = 1/(D d_j) - c (Q - q_j)/(D d_j²)
//                                                          + δ_jm c Σ_i (Q - q_i)/(D d_i²)
// The first two terms of ∂Q/∂q_j are Gaskett et al.'s; the last is q_max's own dependence.
Scalar WireFitter::value_and_gradient(const Eigen::Ref<const Vector>& action,
                                      const Eigen::Ref<const Matrix>& wires,
                                      Matrix& gradient) const {
  const Eigen::Index dims = wires.rows() - 1;
  const Eigen::Index n = wires.cols();
  FIDO_ASSERT(action.size() == dims && n > 0);
  gradient.resize(wires.rows(), n);
  const std::size_t m = best_wire(wires);
  const Scalar q_max = wires(dims, static_cast<Eigen::Index>(m));

  // First pass: distances into the q row of `gradient` (reused as scratch), and the sums.
  Scalar weighted = 0, total = 0;
  for (Eigen::Index i = 0; i < n; ++i) {
    const Scalar q = wires(dims, i);
    const Scalar d =
        (action - wires.col(i).head(dims)).squaredNorm() + smoothing_ * (q_max - q) + k_;
    gradient(dims, i) = d;
    weighted += q / d;
    total += Scalar(1) / d;
  }
  const Scalar value = weighted / total;

  Scalar max_term = 0;
  for (Eigen::Index i = 0; i < n; ++i) {
    const Scalar q = wires(dims, i);
    const Scalar d = gradient(dims, i);
    const Scalar dq_dd = (value - q) / (total * d * d);  // ∂Q/∂d_i
    gradient.col(i).head(dims) = (Scalar(-2) * dq_dd) * (action - wires.col(i).head(dims));
    gradient(dims, i) = Scalar(1) / (total * d) - smoothing_ * dq_dd;
    max_term += dq_dd;
  }
  gradient(dims, static_cast<Eigen::Index>(m)) += smoothing_ * max_term;
  return value;
}

}  // namespace fido::rl
