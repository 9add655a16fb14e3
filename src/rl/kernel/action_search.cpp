#include "rl/kernel/action_search.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "fido/assert.h"

namespace fido::rl::kernel {

using Eigen::Index;

std::size_t grid_levels(std::size_t points, std::size_t dims) {
  std::size_t levels = 2;
  for (;;) {
    std::size_t count = 1;
    for (std::size_t d = 0; d < dims && count <= points; ++d) count *= levels + 1;
    if (count > points) return levels;
    ++levels;
  }
}

ActionSearch::ActionSearch(const KernelShape& shape, std::size_t capacity, std::size_t search_points)
    : shape_(shape),
      levels_(grid_levels(search_points, shape.action_dims)),
      grid_size_(1),
      spacing_(2.0 / static_cast<double>(levels_ - 1)) {
  for (std::size_t d = 0; d < shape.action_dims; ++d) grid_size_ *= levels_;
  const auto n = static_cast<Index>(capacity);
  const auto m = static_cast<Index>(shape.action_dims);
  state_weight_.resize(n);
  mean_weight_.resize(n);
  base_.resize(n);
  slope_.resize(n);
  mean_slope_.resize(m);
  table_.resize(n, m * static_cast<Index>(levels_));
  product_.resize(n);
  grid_mean_.resize(static_cast<Index>(grid_size_));
  kstar_.resize(n);
  candidate_.resize(m);
  best_.resize(m);
  trial_.resize(m);
  gradient_.resize(m);
  trial_gradient_.resize(m);
}

void ActionSearch::prepare(const TransitionModel& model, std::span<const double> state) {
  const Hyperparameters& h = model.hyperparameters();
  n_ = model.size();
  const auto n = static_cast<Index>(n_);
  const std::size_t ds = shape_.state_dims;
  const double inv_ls2 = 1.0 / (h.state_length * h.state_length);
  const auto alpha = model.alpha();
  mean_base_ = 0;
  mean_slope_.setZero();
  for (Index i = 0; i < n; ++i) {
    const double* x = model.input(static_cast<std::size_t>(i));
    double dist = 0, dot = 0;
    for (std::size_t k = 0; k < ds; ++k) {
      dist += (state[k] - x[k]) * (state[k] - x[k]);
      dot += state[k] * x[k];
    }
    const double local = shape_.local_variance * h.local_scale;
    state_weight_(i) = (local > 0 ? local * std::exp(-0.5 * dist * inv_ls2) : 0.0) + h.shared_weight;
    const double p = h.linear_weight > 0 ? polynomial(dot, h.state_degree) : 0.0;
    base_(i) = h.linear_weight * p;
    slope_(i) = h.linear_weight > 0 ? h.linear_weight * (p - 1.0 + shape_.pure_action_weight) : 0.0;
    mean_weight_(i) = alpha(i) * state_weight_(i);
    mean_base_ += alpha(i) * base_(i);
    for (std::size_t d = 0; d < shape_.action_dims; ++d) {
      mean_slope_(static_cast<Index>(d)) += alpha(i) * slope_(i) * x[ds + d];
    }
  }
  double self_dot = 0;
  for (std::size_t k = 0; k < ds; ++k) self_dot += state[k] * state[k];
  self_polynomial_ = polynomial(self_dot, h.state_degree);
  linear_weight_ = h.linear_weight;
  shared_weight_ = h.shared_weight;
  local_scale_ = h.local_scale;
}

void ActionSearch::grid_point(std::size_t index, double* u) const {
  for (std::size_t d = 0; d < shape_.action_dims; ++d) {
    u[d] = -1.0 + spacing_ * static_cast<double>(index % levels_);
    index /= levels_;
  }
}

void ActionSearch::evaluate_grid(const TransitionModel& model) {
  const auto n = static_cast<Index>(n_);
  const std::size_t ds = shape_.state_dims, m = shape_.action_dims;
  const double la = model.hyperparameters().action_length;
  const double inv_la2 = 1.0 / (la * la);
  // exp(-(g_l - x)^2 / (2 la^2)) along the grid g_l = -1 + l h by recurrence, from the level
  // nearest x (the largest value) outwards: e_{l+1} = e_l r_l with r_{l+1} = r_l exp(-h^2 / la^2),
  // and the same downwards. Three exponentials per point and dimension instead of L; where the
  // values underflow to 0 they are below 1e-308 of the peak.
  const double h = spacing_, q = std::exp(-h * h * inv_la2);
  const auto last = static_cast<std::ptrdiff_t>(levels_) - 1;
  for (std::size_t d = 0; d < m; ++d) {
    const auto column0 = static_cast<Index>(d * levels_);
    for (Index i = 0; i < n; ++i) {
      const double x = model.input(static_cast<std::size_t>(i))[ds + d];
      const auto peak = std::clamp<std::ptrdiff_t>(std::lround((x + 1) / h), 0, last);
      const double gap = -1 + h * static_cast<double>(peak) - x;
      const double e = std::exp(-0.5 * gap * gap * inv_la2);
      table_(i, column0 + peak) = e;
      double value = e, ratio = std::exp(-0.5 * (2 * h * gap + h * h) * inv_la2);
      for (std::ptrdiff_t l = peak + 1; l <= last; ++l) {
        value *= ratio;
        ratio *= q;
        table_(i, column0 + l) = value;
      }
      value = e;
      ratio = std::exp(-0.5 * (-2 * h * gap + h * h) * inv_la2);
      for (std::ptrdiff_t l = peak - 1; l >= 0; --l) {
        value *= ratio;
        ratio *= q;
        table_(i, column0 + l) = value;
      }
    }
  }
  for (std::size_t index = 0; index < grid_size_; ++index) {
    grid_point(index, candidate_.data());
    std::size_t rest = index;
    auto product = product_.head(n);
    product = table_.col(static_cast<Index>(rest % levels_));
    rest /= levels_;
    for (std::size_t d = 1; d < m; ++d) {
      product.array() *= table_.col(static_cast<Index>(d * levels_ + rest % levels_)).array();
      rest /= levels_;
    }
    grid_mean_(static_cast<Index>(index)) =
        mean_weight_.head(n).dot(product) + mean_base_ + mean_slope_.dot(candidate_);
  }
}

double ActionSearch::prior_variance(const double* u) const {
  double uu = 0;
  for (std::size_t d = 0; d < shape_.action_dims; ++d) uu += u[d] * u[d];
  return shape_.local_variance * local_scale_ + shared_weight_ +
         linear_weight_ * (self_polynomial_ + (self_polynomial_ - 1.0 + shape_.pure_action_weight) * uu);
}

void ActionSearch::mean_and_sigma(const TransitionModel& model, const double* u, double& mean,
                                  double& sigma) {
  const auto n = static_cast<Index>(n_);
  const std::size_t ds = shape_.state_dims, m = shape_.action_dims;
  const double la = model.hyperparameters().action_length;
  const double inv_la2 = 1.0 / (la * la);
  auto kstar = kstar_.head(n);
  for (Index i = 0; i < n; ++i) {
    const double* x = model.input(static_cast<std::size_t>(i)) + ds;
    double dist = 0, dot = 0;
    for (std::size_t d = 0; d < m; ++d) {
      dist += (u[d] - x[d]) * (u[d] - x[d]);
      dot += u[d] * x[d];
    }
    kstar(i) = state_weight_(i) * std::exp(-0.5 * dist * inv_la2) + base_(i) + slope_(i) * dot;
  }
  mean = kstar.dot(model.alpha());
  model.factor().solve_lower(kstar);
  sigma = std::sqrt(std::max(0.0, prior_variance(u) - kstar.squaredNorm()));
}

double ActionSearch::value_and_gradient(const TransitionModel& model, const double* u,
                                        Eigen::VectorXd& gradient) const {
  const auto n = static_cast<Index>(n_);
  const std::size_t ds = shape_.state_dims, m = shape_.action_dims;
  const double la = model.hyperparameters().action_length;
  const double inv_la2 = 1.0 / (la * la);
  // mu = sum_i w_i e_i + b0 + b.u and d mu / d u = sum_i w_i e_i (u_i - u) / la^2 + b, with
  // e_i = exp(-|u - u_i|^2 / (2 la^2)).
  double mean = mean_base_;
  gradient = mean_slope_;
  for (std::size_t d = 0; d < m; ++d) mean += mean_slope_(static_cast<Index>(d)) * u[d];
  for (Index i = 0; i < n; ++i) {
    if (mean_weight_(i) == 0) continue;
    const double* x = model.input(static_cast<std::size_t>(i)) + ds;
    double dist = 0;
    for (std::size_t d = 0; d < m; ++d) dist += (u[d] - x[d]) * (u[d] - x[d]);
    const double e = mean_weight_(i) * std::exp(-0.5 * dist * inv_la2);
    mean += e;
    for (std::size_t d = 0; d < m; ++d) gradient(static_cast<Index>(d)) += e * inv_la2 * (x[d] - u[d]);
  }
  return mean;
}

double ActionSearch::climb(const TransitionModel& model, double* u, double value) {
  const std::size_t m = shape_.action_dims;
  // Steps of half a grid cell along the gradient, halved after each step that does not improve.
  value_and_gradient(model, u, gradient_);
  double step = 0.5 * spacing_;
  for (int iteration = 0; iteration < 6; ++iteration) {
    const double norm = gradient_.norm();
    if (!(norm > 0)) break;
    for (std::size_t d = 0; d < m; ++d) {
      trial_(static_cast<Index>(d)) = std::clamp(u[d] + step * gradient_(static_cast<Index>(d)) / norm, -1.0, 1.0);
    }
    const double trial_value = value_and_gradient(model, trial_.data(), trial_gradient_);
    if (trial_value > value) {
      value = trial_value;
      for (std::size_t d = 0; d < m; ++d) u[d] = trial_(static_cast<Index>(d));
      gradient_.swap(trial_gradient_);
    } else {
      step *= 0.5;
    }
  }
  return value;
}

double ActionSearch::mean_and_gradient(const TransitionModel& model, std::span<const double> state,
                                       std::span<const double> u, Eigen::VectorXd& gradient) {
  prepare(model, state);
  return value_and_gradient(model, u.data(), gradient);
}

double ActionSearch::greedy(const TransitionModel& model, std::span<const double> state,
                            std::span<double> u) {
  FIDO_ASSERT(state.size() == shape_.state_dims && u.size() == shape_.action_dims);
  prepare(model, state);
  evaluate_grid(model);
  Index best = 0;
  grid_mean_.maxCoeff(&best);
  grid_point(static_cast<std::size_t>(best), u.data());
  return climb(model, u.data(), grid_mean_(best));
}

double ActionSearch::optimistic(const TransitionModel& model, std::span<const double> state,
                                double beta, Rng& rng, std::span<double> u) {
  FIDO_ASSERT(state.size() == shape_.state_dims && u.size() == shape_.action_dims);
  const std::size_t m = shape_.action_dims;
  prepare(model, state);
  evaluate_grid(model);
  double best_score = -std::numeric_limits<double>::infinity(), best_ratio = 1;
  const auto consider = [&](const double* point) {
    double mean = 0, sigma = 0;
    mean_and_sigma(model, point, mean, sigma);
    const double score = mean + beta * sigma;
    if (score > best_score) {
      best_score = score;
      const double prior = std::sqrt(prior_variance(point));
      best_ratio = prior > 0 ? std::min(1.0, sigma / prior) : 0.0;
      for (std::size_t d = 0; d < m; ++d) best_(static_cast<Index>(d)) = point[d];
    }
  };
  for (std::size_t index = 0; index < grid_size_; ++index) {
    grid_point(index, candidate_.data());
    consider(candidate_.data());
  }
  // Around the best grid point: random points within half a grid step (the box clamps them).
  trial_ = best_;  // the centre (climb() below reuses trial_ afterwards)
  for (int k = 0; k < 4; ++k) {
    for (std::size_t d = 0; d < m; ++d) {
      candidate_(static_cast<Index>(d)) =
          std::clamp(trial_(static_cast<Index>(d)) + rng.uniform(-0.5, 0.5) * spacing_, -1.0, 1.0);
    }
    consider(candidate_.data());
  }
  // The greedy point: exploitation is always a candidate.
  Index best_grid = 0;
  grid_mean_.maxCoeff(&best_grid);
  grid_point(static_cast<std::size_t>(best_grid), candidate_.data());
  climb(model, candidate_.data(), grid_mean_(best_grid));
  consider(candidate_.data());
  for (std::size_t d = 0; d < m; ++d) u[d] = best_(static_cast<Index>(d));
  return best_ratio;
}

}  // namespace fido::rl::kernel
