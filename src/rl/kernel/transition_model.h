// The Gaussian process over the learner's memory of transitions (s, u, r, s') with fitted-Q
// targets y: the points in the order they came (column 0 is the oldest), the Cholesky factor of
// A = K + noise * I kept up to date as points come and go, and alpha = A^-1 y, so that
//   mu(x) = k(x)^T alpha,   sigma^2(x) = k(x, x) - k(x)^T A^-1 k(x)          (GP posterior).
// The prior mean is zero: an untried action is worth nothing, which beat subtracting the mean
// target (docs/algorithm.md).
//
// A point may carry a noise scale s >= 1 (its noise variance is noise * s: it counts for 1 / s of an
// observation) and belong to a credit group: the points one late reward was given to, of which one,
// unknown, earned it (KernelQLearner::learn_credited, credit_assignment.h). A point's credit weight
// is its prior probability of being the one (the delay weight); 1 and group 0 (none) for a point
// learned alone.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include <Eigen/Core>

#include "rl/kernel/combined_kernel.h"
#include "rl/kernel/incremental_cholesky.h"

namespace fido::rl::kernel {

// The smallest responsibility reassign_credit() gives a member: its noise scale is at most 1000.
inline constexpr double kMinResponsibility = 1e-3;

// How a point was credited (above): its noise scale (>= 1), credit weight (in (0, 1]) and group.
struct PointCredit {
  double noise_scale = 1.0;
  double weight = 1.0;
  std::uint64_t group = 0;  // 0: none
};

class TransitionModel {
 public:
  TransitionModel(const KernelShape& shape, std::size_t capacity, const Hyperparameters& h);

  const KernelShape& shape() const { return shape_; }
  const Hyperparameters& hyperparameters() const { return h_; }
  std::size_t size() const { return size_; }
  std::size_t capacity() const { return capacity_; }

  // Point i's input [s, u], reward, next state and target.
  const double* input(std::size_t i) const { return inputs_.col(static_cast<Eigen::Index>(i)).data(); }
  double reward(std::size_t i) const { return rewards_(static_cast<Eigen::Index>(i)); }
  std::span<const double> next_state(std::size_t i) const {
    return {next_states_.col(static_cast<Eigen::Index>(i)).data(), shape_.state_dims};
  }
  double target(std::size_t i) const { return targets_(static_cast<Eigen::Index>(i)); }
  void set_target(std::size_t i, double y) { targets_(static_cast<Eigen::Index>(i)) = y; }
  // Point i's noise scale, credit weight and credit group (0: none).
  double noise_scale(std::size_t i) const { return noise_scales_(static_cast<Eigen::Index>(i)); }
  double credit_weight(std::size_t i) const { return credit_weights_(static_cast<Eigen::Index>(i)); }
  std::uint64_t group(std::size_t i) const { return groups_[i]; }
  // Sets point i's noise scale (>= 1, finite); factor_again() makes the factor follow.
  void set_noise_scale(std::size_t i, double s) { noise_scales_(static_cast<Eigen::Index>(i)) = s; }
  Eigen::Ref<const Eigen::VectorXd> noise_scales() const {
    return noise_scales_.head(static_cast<Eigen::Index>(size_));
  }
  // All inputs (input_dims x size) and targets, for hyperparameter search.
  Eigen::Ref<const Eigen::MatrixXd> inputs() const {
    return inputs_.leftCols(static_cast<Eigen::Index>(size_));
  }
  Eigen::Ref<const Eigen::VectorXd> targets() const {
    return targets_.head(static_cast<Eigen::Index>(size_));
  }
  Eigen::Ref<const Eigen::VectorXd> alpha() const {
    return alpha_.head(static_cast<Eigen::Index>(size_));
  }
  const IncrementalCholesky& factor() const { return factor_; }
  double jitter() const { return jitter_; }

  // Adds a point, first dropping the oldest when the memory is full. Leaves alpha stale:
  // update_alpha() after the targets are final.
  void add(std::span<const double> input, double reward, std::span<const double> next_state,
           double target, const PointCredit& credit = {});
  // Factors again from scratch (after set_noise_scale()); leaves alpha stale.
  void factor_again();
  // The E-step of credit assignment (credit_assignment.cpp): re-estimates every credit group's
  // responsibilities under the model fitted to everything else, sets each member's noise scale to
  // 1 / max(rho, kMinResponsibility), and factors again if one changed (true then; alpha is left
  // stale). reward_noise: the person's reward sd around what the model expects, > 0. Needs alpha
  // current.
  bool reassign_credit(double reward_noise);
  // Keeps the newest `count` points (count >= 1) and factors again.
  void keep_newest(std::size_t count);
  // New hyperparameters: factors again.
  void set_hyperparameters(const Hyperparameters& h);
  void clear();
  // alpha = A^-1 y.
  void update_alpha();

  // ln p(y | current hyperparameters) = -1/2 y^T alpha - 1/2 ln det A - n/2 ln 2 pi, from the
  // factor and alpha as they stand (after update_alpha()). 0 for an empty memory.
  double log_likelihood() const;
  // mu(x) and sigma^2(x) at an input [s, u].
  double mean(const double* x) const;
  double variance(const double* x) const;

  // Persistence: everything is restored as saved, factor included (factoring again would not
  // reproduce its last bits). False when the sizes do not fit or the factor is not valid.
  bool restore(const Hyperparameters& h, double jitter, const Eigen::MatrixXd& inputs,
               const Eigen::VectorXd& rewards, const Eigen::MatrixXd& next_states,
               const Eigen::VectorXd& targets, std::span<const double> factor_lower_triangle,
               const Eigen::VectorXd& alpha, const Eigen::VectorXd& noise_scales,
               const Eigen::VectorXd& credit_weights, std::span<const std::uint64_t> groups);

 private:
  // Factors K + (noise + jitter) I from scratch, raising the jitter until it succeeds.
  void refactor();

  KernelShape shape_;
  std::size_t capacity_;
  Hyperparameters h_;
  std::size_t size_ = 0;
  Eigen::MatrixXd inputs_;       // input_dims x capacity
  Eigen::VectorXd rewards_;      // capacity
  Eigen::MatrixXd next_states_;  // state_dims x capacity
  Eigen::VectorXd targets_;      // capacity
  Eigen::VectorXd alpha_;        // capacity
  Eigen::VectorXd noise_scales_, credit_weights_;  // capacity
  std::vector<std::uint64_t> groups_;              // capacity
  IncrementalCholesky factor_;
  double jitter_ = 0;  // added to the diagonal beyond the noise, after a failed factorisation
  mutable Eigen::VectorXd column_;  // capacity: k(x) against the memory
  Eigen::MatrixXd gram_;            // capacity x capacity, for refactor() and reassign_credit()
  std::vector<double> group_scratch_;  // reassign_credit(): grows to a group's m^2 + 2m, kept
};

}  // namespace fido::rl::kernel
