// The kernel learner's searches over the (normalised) action box u in [-1, 1]^m for one state:
//   greedy:     argmax mu(s, u)                   (best_action, and the max of fitted-Q targets)
//   optimistic: argmax mu(s, u) + beta sigma(s, u)  (choose_action: upper-confidence exploration)
// For a fixed state the model's mean separates into per-point weights times an action kernel,
//   mu(s, u) = sum_i q_i exp(-|u - u_i|^2 / (2 la^2)) + b0 + b.u,
// so a grid of L levels per dimension (L^m <= search_points, corners included) costs one table of
// m L n exponentials and L^m n products, not L^m full kernel evaluations. The greedy search then
// climbs the gradient from the best grid point; the optimistic one also scores the greedy point
// and a few random points within half a grid step of its best grid point.
#pragma once

#include <cstddef>
#include <span>

#include <Eigen/Core>

#include "fido/rng.h"
#include "rl/kernel/transition_model.h"

namespace fido::rl::kernel {

// The largest L >= 2 with L^dims <= points (points >= 2^dims).
std::size_t grid_levels(std::size_t points, std::size_t dims);

class ActionSearch {
 public:
  ActionSearch(const KernelShape& shape, std::size_t capacity, std::size_t search_points);

  // Writes argmax_u mu(state, u) to `u` (action_dims values) and returns the maximum.
  double greedy(const TransitionModel& model, std::span<const double> state, std::span<double> u);
  // Writes argmax_u mu + beta sigma to `u`; returns sigma / prior standard deviation there.
  double optimistic(const TransitionModel& model, std::span<const double> state, double beta,
                    Rng& rng, std::span<double> u);
  // mu(state, u) and d mu / d u (into `gradient`, action_dims values), as the greedy search's
  // gradient steps compute them; for tests.
  double mean_and_gradient(const TransitionModel& model, std::span<const double> state,
                           std::span<const double> u, Eigen::VectorXd& gradient);

 private:
  // Per-point factors of the kernel for `state` (weights, global part's constant and slope).
  void prepare(const TransitionModel& model, std::span<const double> state);
  // The action-kernel table for the grid, and each grid point's mean into grid_mean_.
  void evaluate_grid(const TransitionModel& model);
  // The grid point of flat index `index` into u.
  void grid_point(std::size_t index, double* u) const;
  // mu and sigma at u (k* against the memory, then a triangular solve).
  void mean_and_sigma(const TransitionModel& model, const double* u, double& mean, double& sigma);
  double prior_variance(const double* u) const;
  // mu at u, and its gradient into `gradient`.
  double value_and_gradient(const TransitionModel& model, const double* u, Eigen::VectorXd& gradient) const;
  // Gradient ascent on mu from u (in place); returns mu there.
  double climb(const TransitionModel& model, double* u, double value);

  KernelShape shape_;
  std::size_t levels_, grid_size_;
  double spacing_;
  std::size_t n_ = 0;  // model size at prepare()
  Eigen::VectorXd state_weight_;  // v exp(-|s - s_i|^2 / (2 ls^2)) + w
  Eigen::VectorXd mean_weight_;   // alpha_i * state_weight_i
  Eigen::VectorXd base_;          // c P_i
  Eigen::VectorXd slope_;         // c (P_i - 1 + rho)
  Eigen::VectorXd mean_slope_;    // b = sum alpha_i slope_i u_i (action_dims)
  double mean_base_ = 0;          // b0 = sum alpha_i base_i
  double self_polynomial_ = 0;    // P(s, s)
  double linear_weight_ = 0;      // c
  double shared_weight_ = 0;      // w
  double local_scale_ = 1.0;      // lambda
  Eigen::MatrixXd table_;         // n x (action_dims * levels): exp(-(g_l - u_id)^2 / (2 la^2))
  Eigen::VectorXd product_;       // n: the action kernel of one grid point against each point
  Eigen::VectorXd grid_mean_;     // grid_size
  Eigen::VectorXd kstar_;         // n
  Eigen::VectorXd candidate_, best_, trial_, gradient_, trial_gradient_;  // action_dims each
};

}  // namespace fido::rl::kernel
