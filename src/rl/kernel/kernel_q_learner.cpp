// fido::KernelQLearner: the learning loop around the kernel model (docs/algorithm.md, "Kernel
// Q-learning"). One reward():
//   1. y = r + discount * max_u' mu(s', u')                      (fitted-Q target, with the model
//      before this point);
//   2. the change detector's CUSUM step for (x, y), x = (s, u);
//   3. x joins the memory (the oldest point leaves a full memory: a rank-one downdate); after a
//      detected change only the points since the change stay;
//   4. targets_per_reward stored targets are recomputed with the new model, round-robin;
//   5. one step of the hyperparameter search (a move factors the memory again), the action
//      length-scale held while the memory holds at most action_length_hold_points (32) points and
//      a constant explains the targets as well as the model does;
//   6. alpha = A^-1 y, and the optimistic action for s' is prepared for the next choose_action().
#include "fido/kernel_q_learner.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <utility>

#include <Eigen/Cholesky>

#include "rl/kernel/kernel_q_learner_impl.h"
#include "util/checks.h"

namespace fido {

using Eigen::Index;
namespace kernel = rl::kernel;

namespace {

constexpr std::string_view kOwner = "KernelQLearner";

kernel::KernelShape shape_of(const KernelQLearnerConfig& c) {
  return {c.state_dims, c.action_dims(), c.local_variance, c.pure_action_weight};
}

kernel::HyperparameterAxes axes_of(const KernelQLearnerConfig& c) {
  return {c.state_length_scales,   c.action_length_scales, c.linear_weights,
          c.noise_variances,       c.state_degrees,        c.shared_action_weights,
          c.local_variance_scales, c.state_length_prior,   c.state_length_prior_width,
          c.local_variance_prior_width};
}

double log_normal_density(double y, double mean, double variance) {
  const double d = y - mean;
  return -0.5 * (d * d / variance + std::log(2 * std::numbers::pi * variance));
}

}  // namespace

KernelQLearner::Impl::Impl(KernelQLearnerConfig c)
    : config((c.validate(), std::move(c))),
      shape(shape_of(config)),
      rng(config.seed),
      model(shape, config.memory_capacity, axes_of(config).at(axes_of(config).start())),
      search(shape, axes_of(config), config.memory_capacity),
      actions(shape, config.memory_capacity, config.search_points),
      pending_state(config.state_dims),
      pending_action(config.action_dims()),
      prepared_state(config.state_dims),
      prepared_action(config.action_dims()),
      input(shape.input_dims()),
      state(config.state_dims),
      next_state(config.state_dims),
      action(config.action_dims()),
      target_action(config.action_dims()),
      window_gram(static_cast<Index>(config.change_window), static_cast<Index>(config.change_window)),
      window_vector(static_cast<Index>(config.change_window)),
      window_alpha(static_cast<Index>(config.change_window)) {}

void KernelQLearner::Impl::clear() {
  rng.reseed(config.seed);
  model.clear();
  search.reset();
  model.set_hyperparameters(search.current());
  target_cursor = 0;
  change_statistic = 0;
  change_run = 0;
  rewards = hyperparameter_moves = changes_detected = 0;
  next_group = 1;
  last_uncertainty = prepared_uncertainty = 1;
  pending = prepared = false;
  // Saved even when unused: a reset learner must save the bytes of a new one.
  for (auto* v : {&pending_state, &pending_action, &prepared_state, &prepared_action}) {
    std::fill(v->begin(), v->end(), 0.0);
  }
}

void KernelQLearner::Impl::load_state(std::span<const double> values, std::vector<double>& into,
                                      const char* what) const {
  if (values.size() != config.state_dims) {
    throw std::invalid_argument(std::string(kOwner) + ": " + what + " has " + std::to_string(values.size()) +
                                " values, expected " + std::to_string(config.state_dims));
  }
  for (std::size_t i = 0; i < values.size(); ++i) {
    if (!std::isfinite(values[i])) {
      throw std::invalid_argument(std::string(kOwner) + ": " + what + "[" + std::to_string(i) +
                                  "] is not finite");
    }
    // The same contract as the other learners in this build: a float build (FIDO_SCALAR=float)
    // refuses a value beyond FLT_MAX, although this learner computes in double and would clamp it.
    if (std::abs(values[i]) > util::kMaxScalarInput) {
      throw std::invalid_argument(std::string(kOwner) + ": " + what + "[" + std::to_string(i) + "] = " +
                                  std::to_string(values[i]) + " is beyond the range of this build's scalar");
    }
  }
  for (std::size_t i = 0; i < values.size(); ++i) into[i] = std::clamp(values[i], -kStateLimit, kStateLimit);
}

void KernelQLearner::Impl::normalise(std::span<const double> a, std::vector<double>& u) const {
  for (std::size_t d = 0; d < a.size(); ++d) {
    const double lo = config.action_min[d], hi = config.action_max[d];
    u[d] = std::clamp(2 * (a[d] - lo) / (hi - lo) - 1, -1.0, 1.0);
  }
}

std::vector<double> KernelQLearner::Impl::denormalise(const std::vector<double>& u) const {
  std::vector<double> a(u.size());
  for (std::size_t d = 0; d < u.size(); ++d) {
    const double lo = config.action_min[d], hi = config.action_max[d];
    a[d] = std::clamp(lo + 0.5 * (u[d] + 1) * (hi - lo), lo, hi);
  }
  return a;
}

double KernelQLearner::Impl::target(double reward, std::span<const double> next) const {
  if (model.size() == 0 || config.discount == 0) return reward;
  return reward + config.discount * actions.greedy(model, next, target_action);
}

bool KernelQLearner::Impl::detect_change(double y) {
  const std::size_t n = model.size();
  const std::size_t w = std::min(config.change_window, n == 0 ? 0 : n - 1);
  if (w == 0) return false;
  const double noise = model.hyperparameters().noise_variance + model.jitter();
  const double* x = input.data();
  const double all = log_normal_density(y, model.mean(x), model.variance(x) + noise);
  // The same GP on the newest w points alone.
  const auto wi = static_cast<Index>(w);
  auto gram = window_gram.topLeftCorner(wi, wi);
  auto k = window_vector.head(wi);
  auto alpha = window_alpha.head(wi);
  const kernel::Hyperparameters& h = model.hyperparameters();
  for (Index j = 0; j < wi; ++j) {
    const double* xj = model.input(n - w + static_cast<std::size_t>(j));
    for (Index i = j; i < wi; ++i) gram(i, j) = kernel::kernel(shape, h, model.input(n - w + static_cast<std::size_t>(i)), xj);
    gram(j, j) += noise;
    k(j) = kernel::kernel(shape, h, xj, x);
    alpha(j) = model.target(n - w + static_cast<std::size_t>(j));
  }
  Eigen::LLT<Eigen::Ref<Eigen::MatrixXd>> llt(gram);
  if (llt.info() != Eigen::Success) return false;
  llt.matrixL().solveInPlace(alpha);
  llt.matrixL().solveInPlace(k);
  // With z = L^-1 y and q = L^-1 k: mu = q.z, sigma^2 = k(x, x) - q.q.
  const double recent_mean = k.dot(alpha);
  const double recent_variance = std::max(0.0, kernel::kernel(shape, h, x, x) - k.squaredNorm()) + noise;
  const double ratio = log_normal_density(y, recent_mean, recent_variance) - all;
  change_statistic = std::max(0.0, change_statistic + ratio);
  change_run = change_statistic > 0 ? change_run + 1 : 0;
  return change_statistic > config.change_threshold;
}

void KernelQLearner::Impl::refresh_targets(std::size_t count) {
  const std::size_t n = model.size();
  count = std::min(count, n);
  for (std::size_t k = 0; k < count; ++k) {
    const std::size_t i = target_cursor % n;
    target_cursor = (i + 1) % n;
    model.set_target(i, target(model.reward(i), model.next_state(i)));
  }
  model.update_alpha();
}

void KernelQLearner::Impl::update(double reward, const kernel::PointCredit& credit, double e_step_noise) {
  // input = [s, u] and next_state are loaded.
  const double y = target(reward, next_state);
  // A group's members learn a reward that only one of them earned: their targets are not evidence
  // of a changed task (with the detector on, live ping-pong was solved in 2 of 30 runs).
  const bool changed = config.change_window > 0 && credit.group == 0 && detect_change(y);
  model.add(input, reward, next_state, y, credit);
  if (changed) {
    // The points since the CUSUM last stood at 0 came after the change: keep those (and this one).
    model.keep_newest(std::max<std::size_t>(1, change_run));
    change_statistic = 0;
    change_run = 0;
    target_cursor = 0;
    search.abandon_sweep();
    ++changes_detected;
    model.update_alpha();
    refresh_targets(model.size());
  } else {
    model.update_alpha();
    refresh_targets(config.targets_per_reward);
  }
  if (e_step_noise > 0 && model.reassign_credit(e_step_noise)) model.update_alpha();
  // While the memory is small and its targets flat, they say nothing about the action
  // length-scale (hyperparameter_search.h).
  const bool hold_action_length =
      model.size() <= config.action_length_hold_points && !kernel::targets_show_variation(model);
  if (search.step(model, hold_action_length)) {
    ++hyperparameter_moves;
    model.set_hyperparameters(search.current());
  }
  model.update_alpha();
  ++rewards;
  prepared = false;
}

double KernelQLearner::Impl::explore(const std::vector<double>& for_state, std::vector<double>& u) {
  return actions.optimistic(model, for_state, config.exploration, rng, u);
}

KernelQLearner::KernelQLearner(KernelQLearnerConfig config) : impl_(std::make_unique<Impl>(std::move(config))) {}
KernelQLearner::KernelQLearner(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
KernelQLearner::~KernelQLearner() = default;
KernelQLearner::KernelQLearner(const KernelQLearner& other) : impl_(std::make_unique<Impl>(*other.impl_)) {}
KernelQLearner& KernelQLearner::operator=(const KernelQLearner& other) {
  if (this != &other) impl_ = std::make_unique<Impl>(*other.impl_);
  return *this;
}
KernelQLearner::KernelQLearner(KernelQLearner&& other) noexcept = default;
KernelQLearner& KernelQLearner::operator=(KernelQLearner&& other) noexcept = default;

std::vector<double> KernelQLearner::choose_action(std::span<const double> state) {
  Impl& m = *impl_;
  m.load_state(state, m.state, "state");
  if (m.prepared && m.state == m.prepared_state) {
    m.pending_action = m.prepared_action;
    m.last_uncertainty = m.prepared_uncertainty;
  } else {
    m.last_uncertainty = m.explore(m.state, m.pending_action);
  }
  m.pending_state = m.state;
  m.pending = true;
  return m.denormalise(m.pending_action);
}

std::vector<double> KernelQLearner::best_action(std::span<const double> state) const {
  const Impl& m = *impl_;
  std::vector<double> s(m.config.state_dims), u(m.config.action_dims());
  m.load_state(state, s, "state");
  m.actions.greedy(m.model, s, u);
  return m.denormalise(u);
}

void KernelQLearner::reward(double reward_value, std::span<const double> new_state) {
  Impl& m = *impl_;
  if (!m.pending) {
    throw std::invalid_argument("KernelQLearner: reward() called with no action pending; call "
                                "choose_action() first");
  }
  util::check_reward(kOwner, reward_value);
  m.load_state(new_state, m.next_state, "new_state");
  std::copy(m.pending_state.begin(), m.pending_state.end(), m.input.begin());
  std::copy(m.pending_action.begin(), m.pending_action.end(), m.input.begin() + static_cast<std::ptrdiff_t>(m.config.state_dims));
  m.update(reward_value);
  m.pending = false;
  // Prepare the next action for the state the robot is now in.
  m.prepared_state = m.next_state;
  m.prepared_uncertainty = m.explore(m.prepared_state, m.prepared_action);
  m.prepared = true;
}

void KernelQLearner::Impl::check_action(std::span<const double> action_value) const {
  if (action_value.size() != config.action_dims()) {
    throw std::invalid_argument("KernelQLearner: action has " + std::to_string(action_value.size()) +
                                " values, expected " + std::to_string(config.action_dims()));
  }
  for (std::size_t d = 0; d < action_value.size(); ++d) {
    if (!std::isfinite(action_value[d])) {
      throw std::invalid_argument("KernelQLearner: action[" + std::to_string(d) + "] is not finite");
    }
  }
}

void KernelQLearner::learn(std::span<const double> state, std::span<const double> action_value,
                           double reward_value, std::span<const double> new_state) {
  Impl& m = *impl_;
  util::check_reward(kOwner, reward_value);
  m.check_action(action_value);
  std::vector<double> s(m.config.state_dims);
  m.load_state(state, s, "state");
  m.load_state(new_state, m.next_state, "new_state");
  m.normalise(action_value, m.action);
  std::copy(s.begin(), s.end(), m.input.begin());
  std::copy(m.action.begin(), m.action.end(), m.input.begin() + static_cast<std::ptrdiff_t>(m.config.state_dims));
  m.update(reward_value);
}

void KernelQLearner::learn_credited(std::span<const CreditedTransition> group, double reward_value,
                                    double reward_noise) {
  Impl& m = *impl_;
  util::check_reward(kOwner, reward_value);
  if (group.empty() || group.size() > kKernelMaxCreditGroup) {
    throw std::invalid_argument("KernelQLearner::learn_credited: the group has " + std::to_string(group.size()) +
                                " transitions; it must have 1 to " + std::to_string(kKernelMaxCreditGroup));
  }
  if (!std::isfinite(reward_noise) || reward_noise <= 0) {
    throw std::invalid_argument("KernelQLearner::learn_credited: reward_noise is " + std::to_string(reward_noise) +
                                "; it must be finite and > 0");
  }
  // Every member is checked before any learns.
  const std::size_t dx = m.shape.input_dims(), ds = m.config.state_dims;
  m.group_inputs.resize(group.size() * dx);
  m.group_next_states.resize(group.size() * ds);
  double total = 0;
  for (std::size_t j = 0; j < group.size(); ++j) {
    const CreditedTransition& t = group[j];
    if (!std::isfinite(t.weight) || t.weight <= 0) {
      throw std::invalid_argument("KernelQLearner::learn_credited: transition " + std::to_string(j) +
                                  " has weight " + std::to_string(t.weight) + "; it must be finite and > 0");
    }
    total += t.weight;
    m.check_action(t.action);
    m.load_state(t.state, m.state, "state");
    m.load_state(t.next_state, m.next_state, "new_state");
    m.normalise(t.action, m.action);
    double* x = m.group_inputs.data() + j * dx;
    std::copy(m.state.begin(), m.state.end(), x);
    std::copy(m.action.begin(), m.action.end(), x + ds);
    std::copy(m.next_state.begin(), m.next_state.end(), m.group_next_states.data() + j * ds);
  }
  if (!std::isfinite(total)) throw std::invalid_argument("KernelQLearner::learn_credited: the weights' sum is not finite");
  const std::uint64_t id = m.next_group++;
  for (std::size_t j = 0; j < group.size(); ++j) {
    const double weight = group[j].weight / total;
    const kernel::PointCredit credit{1.0 / std::max(weight, kernel::kMinResponsibility), weight, id};
    std::copy_n(m.group_inputs.data() + j * dx, dx, m.input.begin());
    std::copy_n(m.group_next_states.data() + j * ds, ds, m.next_state.begin());
    m.update(reward_value, credit, j + 1 == group.size() ? reward_noise : 0.0);
  }
}

KernelQLearner::QPrediction KernelQLearner::predict(std::span<const double> state,
                                                    std::span<const double> action_value) const {
  const Impl& m = *impl_;
  m.check_action(action_value);
  std::vector<double> x(m.shape.input_dims()), s(m.config.state_dims), u(m.config.action_dims());
  m.load_state(state, s, "state");
  m.normalise(action_value, u);
  std::copy(s.begin(), s.end(), x.begin());
  std::copy(u.begin(), u.end(), x.begin() + static_cast<std::ptrdiff_t>(m.config.state_dims));
  return {m.model.mean(x.data()), std::sqrt(std::max(0.0, m.model.variance(x.data())))};
}

void KernelQLearner::reset() { impl_->clear(); }

LearnerStats KernelQLearner::stats() const {
  const Impl& m = *impl_;
  LearnerStats s;
  s.uncertainty = m.last_uncertainty;
  s.temperature = m.config.exploration;
  s.replay_size = m.model.size();
  s.rewards = m.rewards;
  s.architecture_changes = m.hyperparameter_moves;
  return s;
}

double KernelQLearner::uncertainty() const { return impl_->last_uncertainty; }
const KernelQLearnerConfig& KernelQLearner::config() const { return impl_->config; }

}  // namespace fido
