// The E-step of credit assignment for late rewards (docs/live-training.md, "The mixture
// likelihood"). A person's reward r rates one transition of its credit window, and which one is
// unknown. Each member j of the window is a point of its own with target y_j (from the whole r) and
// noise variance noise * s_j, s_j = 1 / rho_j, so that it counts for rho_j of an observation; rho_j
// is its responsibility for r,
//   rho_j ∝ w_j * N(r; m_j, v_j + reward_noise^2),
// w_j its delay weight (the prior) and m_j, v_j the immediate reward that the model fitted to every
// point outside the group expects of it, with its latent variance. Re-estimated for every group
// after every reward, a reward's credit moves to the member that the rest of the data explain.
//
// The leave-group-out predictive of a group G's targets (Rasmussen and Williams, Gaussian Processes
// for Machine Learning, §5.4.2, for a block): with B = (A^-1)_GG and alpha = A^-1 y,
//   y_G | rest ~ N(y_G - B^-1 alpha_G, B^-1),
// noise included. The immediate reward is the target less the discounted next value the target
// holds, m_j = mean_j - (y_j - r_j), and v_j = (B^-1)_jj - noise * s_j - jitter. B comes from the
// columns of L^-1 for the group's points (A = L L^T, A^-1 = L^-T L^-1): column j of L^-1 is zero
// above row j, so all groups cost about n^3 / 6 multiply-adds, against n^3 for the whole inverse.
#include <algorithm>
#include <cmath>
#include <limits>

#include <Eigen/Cholesky>

#include "fido/assert.h"
#include "rl/kernel/transition_model.h"

namespace fido::rl::kernel {

using Eigen::Index;

bool TransitionModel::reassign_credit(double reward_noise) {
  FIDO_ASSERT(std::isfinite(reward_noise) && reward_noise > 0);
  const auto n = static_cast<Index>(size_);
  const auto lower = factor_.factor();
  const double person = reward_noise * reward_noise;
  bool changed = false;
  Index begin = 0;
  while (begin < n) {
    const std::uint64_t group = groups_[static_cast<std::size_t>(begin)];
    Index end = begin + 1;
    while (group != 0 && end < n && groups_[static_cast<std::size_t>(end)] == group) ++end;
    const Index m = end - begin;
    if (group == 0 || m < 2) {
      begin = end;
      continue;
    }
    // Columns begin..end-1 of L^-1, below the diagonal, into gram_ (unused until the refactor).
    for (Index j = begin; j < end; ++j) {
      auto column = gram_.col(j).segment(j, n - j);
      column.setZero();
      column(0) = 1;
      lower.block(j, j, n - j, n - j).triangularView<Eigen::Lower>().solveInPlace(column);
    }
    const auto count = static_cast<std::size_t>(m);
    group_scratch_.resize(std::max(group_scratch_.size(), count * count + 2 * count));
    Eigen::Map<Eigen::MatrixXd> block(group_scratch_.data(), m, m);
    Eigen::Map<Eigen::VectorXd> mean(group_scratch_.data() + count * count, m);
    Eigen::Map<Eigen::VectorXd> unit(group_scratch_.data() + count * count + count, m);
    for (Index a = 0; a < m; ++a) {
      for (Index c = 0; c <= a; ++c) {
        const Index from = begin + a;  // column begin + c is zero above its row, begin + a's too
        block(a, c) = gram_.col(begin + a).segment(from, n - from).dot(gram_.col(begin + c).segment(from, n - from));
      }
    }
    Eigen::LLT<Eigen::Ref<Eigen::MatrixXd>> llt(block);
    if (llt.info() != Eigen::Success) {  // B is positive definite in exact arithmetic; leave G be
      begin = end;
      continue;
    }
    mean = alpha_.segment(begin, m);
    llt.solveInPlace(mean);
    mean = targets_.segment(begin, m) - mean;  // the leave-group-out predictive mean of y_G
    double top = -std::numeric_limits<double>::infinity();
    for (Index k = 0; k < m; ++k) {
      unit.setZero();
      unit(k) = 1;
      llt.solveInPlace(unit);
      const Index i = begin + k;
      const double r = rewards_(i);
      const double immediate = mean(k) - (targets_(i) - r);
      const double latent = std::max(0.0, unit(k) - h_.noise_variance * noise_scales_(i) - jitter_);
      const double variance = latent + person;
      const double z = r - immediate;
      // mean(k) is used up: it now holds the log of rho_k's numerator.
      mean(k) = std::log(std::max(credit_weights_(i), 1e-12)) - 0.5 * z * z / variance - 0.5 * std::log(variance);
      top = std::max(top, mean(k));
    }
    double sum = 0;
    for (Index k = 0; k < m; ++k) sum += (mean(k) = std::exp(mean(k) - top));
    for (Index k = 0; k < m; ++k) {
      const double scale = 1.0 / std::max(mean(k) / sum, kMinResponsibility);
      if (std::abs(scale - noise_scales_(begin + k)) > 1e-9) {
        noise_scales_(begin + k) = scale;
        changed = true;
      }
    }
    begin = end;
  }
  if (changed) factor_again();
  return changed;
}

}  // namespace fido::rl::kernel
