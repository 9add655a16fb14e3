// The state behind fido::KernelQLearner (internal; kernel_q_learner.cpp, kernel_q_learner_io.cpp).
#pragma once

#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "fido/kernel_q_learner.h"
#include "fido/rng.h"
#include "rl/kernel/action_search.h"
#include "rl/kernel/hyperparameter_search.h"
#include "rl/kernel/transition_model.h"

namespace fido {

struct KernelQLearner::Impl {
  explicit Impl(KernelQLearnerConfig config);

  KernelQLearnerConfig config;
  rl::kernel::KernelShape shape;
  Rng rng;
  rl::kernel::TransitionModel model;
  rl::kernel::HyperparameterSearch search;
  mutable rl::kernel::ActionSearch actions;  // scratch only: best_action() is const

  std::size_t target_cursor = 0;   // the next stored target to refresh
  double change_statistic = 0;     // the CUSUM of log-likelihood ratios (>= 0)
  std::size_t change_run = 0;      // rewards since the CUSUM last stood at 0
  std::uint64_t rewards = 0;
  std::uint64_t hyperparameter_moves = 0;
  std::uint64_t changes_detected = 0;
  std::uint64_t next_group = 1;    // the credit group of the next learn_credited() (0: none)
  double last_uncertainty = 1;     // sigma / prior sigma at the last chosen action

  bool pending = false;            // an action from choose_action() awaits its reward
  std::vector<double> pending_state, pending_action;  // the action normalised to [-1, 1]
  bool prepared = false;           // the next optimistic action, computed at the end of reward()
  std::vector<double> prepared_state, prepared_action;
  double prepared_uncertainty = 1;

  // Scratch.
  std::vector<double> input, state, next_state, action;
  std::vector<double> group_inputs, group_next_states;  // learn_credited(): checked members
  mutable std::vector<double> target_action;
  Eigen::MatrixXd window_gram;  // change_window x change_window
  Eigen::VectorXd window_vector, window_alpha;

  void clear();
  // Checks a state argument and copies it, clamped to +-kStateLimit, into `into`.
  void load_state(std::span<const double> values, std::vector<double>& into, const char* what) const;
  // Box <-> [-1, 1] per dimension.
  void normalise(std::span<const double> action_value, std::vector<double>& u) const;
  std::vector<double> denormalise(const std::vector<double>& u) const;

  // The fitted-Q target r + discount * max over u' of mu(s', u').
  double target(double reward, std::span<const double> next) const;
  // Learns from (s, u, r, s'), all checked: the whole of reward() but the next action. A point of
  // a credit group skips the change detector; e_step_noise > 0 (the last member of a group) runs
  // the E-step of credit assignment with that reward noise after the targets are refreshed.
  void update(double reward, const rl::kernel::PointCredit& credit = {}, double e_step_noise = 0);
  // Checks an action argument (size, finite); throws std::invalid_argument.
  void check_action(std::span<const double> action_value) const;
  // The CUSUM step for the new point (input, target y); true when a change is detected.
  bool detect_change(double y);
  // Refreshes `count` stored targets round-robin (alpha must be current), then alpha.
  void refresh_targets(std::size_t count);
  // The optimistic action for `state` (already loaded) into `u`; returns its uncertainty.
  double explore(const std::vector<double>& for_state, std::vector<double>& u);
};

// States are clamped to this magnitude: the polynomial part of the kernel grows as |s|^(2p), and
// beyond it the kernel matrix could not be factored in double.
inline constexpr double kStateLimit = 1000;

}  // namespace fido
