#include "rl/wire_fit/action_selection.h"

#include <cmath>

#include "fido/assert.h"

namespace fido::rl {

void greedy_action(const Eigen::Ref<const Matrix>& wires, Vector& action) {
  const Eigen::Index dims = wires.rows() - 1;
  const auto best = static_cast<Eigen::Index>(WireFitter::best_wire(wires));
  action = wires.col(best).head(dims).cwiseMax(Scalar(-1)).cwiseMin(Scalar(1));
}

const Vector& BoltzmannSelector::select(const Eigen::Ref<const Matrix>& wires,
                                        const WireFitter& fitter, Scalar temperature,
                                        const CandidateConfig& config, Rng& rng) {
  FIDO_ASSERT(temperature > 0);
  const Eigen::Index dims = wires.rows() - 1;
  const Eigen::Index n = wires.cols();
  const auto count = n + static_cast<Eigen::Index>(config.random + config.local);
  candidates_.resize(dims, count);
  values_.resize(count);

  candidates_.leftCols(n) = wires.topRows(dims).cwiseMax(Scalar(-1)).cwiseMin(Scalar(1));
  Eigen::Index c = n;
  for (std::size_t r = 0; r < config.random; ++r, ++c) {
    for (Eigen::Index d = 0; d < dims; ++d) candidates_(d, c) = static_cast<Scalar>(rng.uniform(-1, 1));
  }
  const auto best = static_cast<Eigen::Index>(WireFitter::best_wire(wires));
  for (std::size_t l = 0; l < config.local; ++l, ++c) {
    for (Eigen::Index d = 0; d < dims; ++d) {
      const Scalar v = candidates_(d, best) + config.local_spread * rng.normal_in<Scalar>();
      candidates_(d, c) = std::fmin(Scalar(1), std::fmax(Scalar(-1), v));
    }
  }

  for (Eigen::Index i = 0; i < count; ++i) values_[i] = fitter.value(candidates_.col(i), wires);
  // Eq. 7, shifted by the largest value so exp() cannot overflow.
  const Scalar top = values_.maxCoeff();
  values_ = ((values_.array() - top) / temperature).exp().matrix();
  const double total = static_cast<double>(values_.sum());
  double pick = rng.uniform() * total;
  Eigen::Index chosen = count - 1;
  for (Eigen::Index i = 0; i < count; ++i) {
    pick -= static_cast<double>(values_[i]);
    if (pick < 0) {
      chosen = i;
      break;
    }
  }
  chosen_ = candidates_.col(chosen);
  return chosen_;
}

}  // namespace fido::rl
