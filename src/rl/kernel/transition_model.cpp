#include "rl/kernel/transition_model.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "fido/assert.h"

namespace fido::rl::kernel {

using Eigen::Index;

TransitionModel::TransitionModel(const KernelShape& shape, std::size_t capacity,
                                 const Hyperparameters& h)
    : shape_(shape),
      capacity_(capacity),
      h_(h),
      inputs_(static_cast<Index>(shape.input_dims()), static_cast<Index>(capacity)),
      rewards_(static_cast<Index>(capacity)),
      next_states_(static_cast<Index>(shape.state_dims), static_cast<Index>(capacity)),
      targets_(static_cast<Index>(capacity)),
      alpha_(static_cast<Index>(capacity)),
      noise_scales_(Eigen::VectorXd::Ones(static_cast<Index>(capacity))),
      credit_weights_(Eigen::VectorXd::Ones(static_cast<Index>(capacity))),
      groups_(capacity, 0),
      factor_(capacity),
      column_(static_cast<Index>(capacity)),
      gram_(static_cast<Index>(capacity), static_cast<Index>(capacity)) {}

void TransitionModel::add(std::span<const double> input, double reward,
                          std::span<const double> next_state, double target, const PointCredit& credit) {
  FIDO_ASSERT(input.size() == shape_.input_dims() && next_state.size() == shape_.state_dims);
  if (size_ == capacity_) {
    // Drop the oldest: shift every column left by one, and downdate the factor.
    const auto keep = static_cast<Index>(size_ - 1);
    for (Index j = 0; j < keep; ++j) {
      inputs_.col(j) = inputs_.col(j + 1);
      next_states_.col(j) = next_states_.col(j + 1);
    }
    rewards_.head(keep) = rewards_.segment(1, keep).eval();
    targets_.head(keep) = targets_.segment(1, keep).eval();
    noise_scales_.head(keep) = noise_scales_.segment(1, keep).eval();
    credit_weights_.head(keep) = credit_weights_.segment(1, keep).eval();
    std::copy(groups_.begin() + 1, groups_.begin() + 1 + keep, groups_.begin());
    factor_.remove_first();
    --size_;
  }
  const auto n = static_cast<Index>(size_);
  inputs_.col(n) = Eigen::Map<const Eigen::VectorXd>(input.data(), static_cast<Index>(input.size()));
  next_states_.col(n) =
      Eigen::Map<const Eigen::VectorXd>(next_state.data(), static_cast<Index>(next_state.size()));
  rewards_(n) = reward;
  targets_(n) = target;
  noise_scales_(n) = credit.noise_scale;
  credit_weights_(n) = credit.weight;
  groups_[static_cast<std::size_t>(n)] = credit.group;
  const double* x = inputs_.col(n).data();
  for (Index i = 0; i < n; ++i) column_(i) = kernel(shape_, h_, inputs_.col(i).data(), x);
  const double diagonal = kernel(shape_, h_, x, x) + h_.noise_variance * credit.noise_scale + jitter_;
  ++size_;
  if (factor_.size() != static_cast<std::size_t>(n) || !factor_.append(column_.head(n), diagonal)) {
    refactor();
  }
}

void TransitionModel::keep_newest(std::size_t count) {
  count = std::clamp<std::size_t>(count, 1, std::max<std::size_t>(size_, 1));
  if (count >= size_) return;
  const auto drop = static_cast<Index>(size_ - count);
  const auto keep = static_cast<Index>(count);
  for (Index j = 0; j < keep; ++j) {
    inputs_.col(j) = inputs_.col(j + drop);
    next_states_.col(j) = next_states_.col(j + drop);
    rewards_(j) = rewards_(j + drop);
    targets_(j) = targets_(j + drop);
    noise_scales_(j) = noise_scales_(j + drop);
    credit_weights_(j) = credit_weights_(j + drop);
    groups_[static_cast<std::size_t>(j)] = groups_[static_cast<std::size_t>(j + drop)];
  }
  size_ = count;
  jitter_ = 0;
  refactor();
}

void TransitionModel::set_hyperparameters(const Hyperparameters& h) {
  h_ = h;
  jitter_ = 0;
  refactor();
}

void TransitionModel::factor_again() {
  jitter_ = 0;
  refactor();
}

void TransitionModel::clear() {
  size_ = 0;
  jitter_ = 0;
  factor_.clear();
}

void TransitionModel::refactor() {
  const auto n = static_cast<Index>(size_);
  auto a = gram_.topLeftCorner(n, n);
  double largest = 0;
  for (Index j = 0; j < n; ++j) {
    for (Index i = j; i < n; ++i) a(i, j) = kernel(shape_, h_, inputs_.col(i).data(), inputs_.col(j).data());
    largest = std::max(largest, a(j, j));
  }
  // Jitter grows tenfold from 1e-12 of the largest diagonal entry, so it exceeds that entry (and
  // the factorisation cannot fail) within 13 tries.
  for (int attempt = 0; attempt < 60; ++attempt) {
    for (Index j = 0; j < n; ++j) {
      a(j, j) = kernel(shape_, h_, inputs_.col(j).data(), inputs_.col(j).data()) +
                h_.noise_variance * noise_scales_(j) + jitter_;
    }
    if (factor_.factor(a)) return;
    // Not numerically positive definite (states far outside [-1, 1] make the polynomial part
    // huge): more jitter, relative to the largest diagonal entry.
    jitter_ = jitter_ == 0 ? 1e-12 * std::max(largest, 1.0) : 10 * jitter_;
  }
  FIDO_ASSERT(false);
}

void TransitionModel::update_alpha() {
  const auto n = static_cast<Index>(size_);
  alpha_.head(n) = targets_.head(n);
  factor_.solve(alpha_.head(n));
}

double TransitionModel::log_likelihood() const {
  const auto n = static_cast<Index>(size_);
  if (n == 0) return 0;
  return -0.5 * targets_.head(n).dot(alpha_.head(n)) - 0.5 * factor_.log_determinant() -
         0.5 * static_cast<double>(n) * std::log(2 * std::numbers::pi);
}

double TransitionModel::mean(const double* x) const {
  double m = 0;
  for (Index i = 0; i < static_cast<Index>(size_); ++i) m += alpha_(i) * kernel(shape_, h_, inputs_.col(i).data(), x);
  return m;
}

double TransitionModel::variance(const double* x) const {
  const auto n = static_cast<Index>(size_);
  for (Index i = 0; i < n; ++i) column_(i) = kernel(shape_, h_, inputs_.col(i).data(), x);
  factor_.solve_lower(column_.head(n));
  return std::max(0.0, kernel(shape_, h_, x, x) - column_.head(n).squaredNorm());
}

bool TransitionModel::restore(const Hyperparameters& h, double jitter, const Eigen::MatrixXd& inputs,
                              const Eigen::VectorXd& rewards, const Eigen::MatrixXd& next_states,
                              const Eigen::VectorXd& targets,
                              std::span<const double> factor_lower_triangle,
                              const Eigen::VectorXd& alpha, const Eigen::VectorXd& noise_scales,
                              const Eigen::VectorXd& credit_weights,
                              std::span<const std::uint64_t> groups) {
  const Index n = inputs.cols();
  if (static_cast<std::size_t>(n) > capacity_ || inputs.rows() != static_cast<Index>(shape_.input_dims()) ||
      rewards.size() != n || next_states.cols() != n ||
      next_states.rows() != static_cast<Index>(shape_.state_dims) || targets.size() != n ||
      alpha.size() != n || noise_scales.size() != n || credit_weights.size() != n ||
      groups.size() != static_cast<std::size_t>(n) ||
      factor_lower_triangle.size() != static_cast<std::size_t>(n * (n + 1) / 2)) {
    return false;
  }
  if (!factor_.restore(static_cast<std::size_t>(n), factor_lower_triangle.data())) return false;
  h_ = h;
  jitter_ = jitter;
  size_ = static_cast<std::size_t>(n);
  inputs_.leftCols(n) = inputs;
  rewards_.head(n) = rewards;
  next_states_.leftCols(n) = next_states;
  targets_.head(n) = targets;
  alpha_.head(n) = alpha;
  noise_scales_.head(n) = noise_scales;
  credit_weights_.head(n) = credit_weights;
  std::copy(groups.begin(), groups.end(), groups_.begin());
  return true;
}

}  // namespace fido::rl::kernel
