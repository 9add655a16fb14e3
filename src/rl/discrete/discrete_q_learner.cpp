#include "fido/discrete_q_learner.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "rl/discrete/discrete_q_learner_impl.h"
#include "util/checks.h"

namespace fido {
namespace {

constexpr std::string_view kOwner = "DiscreteQLearnerConfig";

[[noreturn]] void bad(const std::string& field, const std::string& value, const char* rule) {
  util::fail_field(kOwner, field, value, rule);
}

void require(bool ok, const char* field, double value, const char* rule) {
  util::require_field(ok, kOwner, field, value, rule);
}

nn::NetworkShape network_shape(const DiscreteQLearnerConfig& c) {
  nn::NetworkShape s;
  s.inputs = c.state_dims;
  s.hidden = c.hidden_layers;
  s.outputs = c.actions.size();
  s.hidden_activation = c.hidden_activation;
  s.output_activation = nn::Activation::linear;
  return s;
}

const DiscreteQLearnerConfig& validated(const DiscreteQLearnerConfig& c) {
  c.validate();
  return c;
}

}  // namespace

void DiscreteQLearnerConfig::validate() const {
  require(state_dims > 0, "state_dims", static_cast<double>(state_dims), "must be > 0");
  if (actions.empty()) bad("actions", "{}", "needs at least one action");
  for (std::size_t i = 0; i < actions.size(); ++i) {
    if (actions[i].empty() || actions[i].size() != actions.front().size()) {
      bad("actions[" + std::to_string(i) + "]", std::to_string(actions[i].size()) + " values",
          "every action must have the same, non-zero size");
    }
    for (double v : actions[i]) {
      if (!std::isfinite(v)) bad("actions[" + std::to_string(i) + "]", std::to_string(v), "must be finite");
    }
  }
  for (std::size_t l = 0; l < hidden_layers.size(); ++l) {
    require(hidden_layers[l] > 0, "hidden_layers[]", 0.0, "must be > 0");
  }
  if (!nn::is_valid_activation(static_cast<std::uint8_t>(hidden_activation))) {
    bad("hidden_activation", std::to_string(static_cast<int>(hidden_activation)), "unknown activation");
  }
  trainer.validate();
  require(learning_rate > 0 && learning_rate <= 1, "learning_rate", learning_rate, "must be in (0, 1]");
  require(discount >= 0 && discount < 1, "discount", discount, "must be in [0, 1)");
  require(network_steps >= 1, "network_steps", static_cast<double>(network_steps), "must be >= 1");
  const auto e = static_cast<unsigned>(exploration);
  if (e > static_cast<unsigned>(Exploration::epsilon_greedy)) bad("exploration", std::to_string(e), "unknown");
  require(std::isfinite(temperature) && temperature > 0, "temperature", temperature, "must be > 0");
  require(epsilon >= 0 && epsilon <= 1, "epsilon", epsilon, "must be in [0, 1]");
  require(replay_capacity >= 1, "replay_capacity", static_cast<double>(replay_capacity), "must be >= 1");
  // Generous upper bounds on what sets work or memory per call (see ControlSystemConfig).
  require(state_dims <= kMaxDimensions, "state_dims", static_cast<double>(state_dims), "must be <= 65536");
  require(action_dims() <= kMaxDimensions, "actions[0]", static_cast<double>(action_dims()),
          "must have <= 65536 values");
  require(actions.size() <= 65536, "actions", static_cast<double>(actions.size()), "must be <= 65536 actions");
  require(hidden_layers.size() <= 16, "hidden_layers", static_cast<double>(hidden_layers.size()),
          "must have <= 16 layers");
  for (std::size_t width : hidden_layers) {
    require(width <= 4096, "hidden_layers[]", static_cast<double>(width), "must be <= 4096");
  }
  require(network_steps <= 1000, "network_steps", static_cast<double>(network_steps), "must be <= 1000");
  require(replay_capacity <= (std::size_t{1} << 20), "replay_capacity",
          static_cast<double>(replay_capacity), "must be <= 1048576");
  require(replays_per_reward <= 4096, "replays_per_reward", static_cast<double>(replays_per_reward),
          "must be <= 4096");
}

std::vector<std::vector<double>> action_grid(std::span<const double> action_min,
                                             std::span<const double> action_max, std::size_t levels) {
  if (action_min.empty() || action_min.size() != action_max.size()) {
    throw std::invalid_argument("action_grid: the box needs matching, non-empty bounds");
  }
  if (levels < 2) throw std::invalid_argument("action_grid: levels must be >= 2");
  for (std::size_t d = 0; d < action_min.size(); ++d) {
    if (!(action_min[d] < action_max[d]) || !std::isfinite(action_min[d]) || !std::isfinite(action_max[d])) {
      throw std::invalid_argument("action_grid: dimension " + std::to_string(d) + " has an empty box");
    }
  }
  std::size_t total = 1;
  for (std::size_t d = 0; d < action_min.size(); ++d) {
    if (total > 65536 / levels) {
      throw std::invalid_argument("action_grid: levels^dims exceeds 65536 actions");
    }
    total *= levels;
  }
  std::vector<std::vector<double>> grid = {{}};
  for (std::size_t d = 0; d < action_min.size(); ++d) {
    std::vector<std::vector<double>> next;
    next.reserve(grid.size() * levels);
    for (const auto& prefix : grid) {
      for (std::size_t i = 0; i < levels; ++i) {
        auto a = prefix;
        a.push_back(action_min[d] + (action_max[d] - action_min[d]) * static_cast<double>(i) /
                                        static_cast<double>(levels - 1));
        next.push_back(std::move(a));
      }
    }
    grid = std::move(next);
  }
  return grid;
}

DiscreteQLearner::Impl::Impl(DiscreteQLearnerConfig cfg)
    : config(std::move(validated(cfg))),
      rng(config.seed),
      net(network_shape(config), rng),
      trainer(config.trainer),
      replay(config.replay_capacity, config.state_dims, 1) {
  pending_state = Vector::Zero(static_cast<Eigen::Index>(config.state_dims));
  state_buffer = pending_state;
  next_state_buffer = pending_state;
  index_buffer = Vector::Zero(1);
}

void DiscreteQLearner::Impl::load_state(std::span<const double> state, Vector& into,
                                        const char* what) const {
  util::copy_finite_state("DiscreteQLearner", what, state, config.state_dims, into);
}

std::size_t DiscreteQLearner::Impl::explore(const Vector& q) {
  const auto n = static_cast<std::size_t>(q.size());
  if (config.exploration == Exploration::epsilon_greedy) {
    if (rng.uniform() < config.epsilon) return rng.below(n);
    Eigen::Index best = 0;
    q.maxCoeff(&best);
    return static_cast<std::size_t>(best);
  }
  // Eq. 7 over the discrete actions.
  const Scalar top = q.maxCoeff();
  const auto t = static_cast<Scalar>(config.temperature);
  double total = 0;
  for (Eigen::Index i = 0; i < q.size(); ++i) total += std::exp(static_cast<double>((q[i] - top) / t));
  double pick = rng.uniform() * total;
  for (Eigen::Index i = 0; i < q.size(); ++i) {
    pick -= std::exp(static_cast<double>((q[i] - top) / t));
    if (pick < 0) return static_cast<std::size_t>(i);
  }
  return n - 1;
}

double DiscreteQLearner::Impl::update(const Eigen::Ref<const Vector>& state, std::size_t action,
                                      Scalar reward, const Eigen::Ref<const Vector>& next_state) {
  const auto a = static_cast<Eigen::Index>(action);
  const auto gamma = static_cast<Scalar>(config.discount);
  const Scalar future = gamma > 0 ? net.forward(next_state, ws_next).maxCoeff() : Scalar(0);
  const Scalar q = net.forward(state, ws)[a];
  // Eq. 3 gives the new value of the taken action; the other outputs keep theirs.
  const auto alpha = static_cast<Scalar>(config.learning_rate);
  const Scalar target = (1 - alpha) * q + alpha * (reward + gamma * future);
  for (std::size_t step = 0; step < config.network_steps; ++step) {
    const Vector& out = step == 0 ? ws.activations.back() : net.forward(state, ws);
    output_gradient.setZero(out.size());
    output_gradient[a] = out[a] - target;
    gradient.zeros_like(net.parameters());
    net.backward(ws, output_gradient, gradient);
    if (!gradient.all_finite()) break;  // never let an overflow into the weights
    trainer.step(net.parameters(), gradient);
  }
  return static_cast<double>((target - q) * (target - q));
}

DiscreteQLearner::DiscreteQLearner(DiscreteQLearnerConfig config)
    : impl_(std::make_unique<Impl>(std::move(config))) {}
DiscreteQLearner::DiscreteQLearner(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
DiscreteQLearner::~DiscreteQLearner() = default;
DiscreteQLearner::DiscreteQLearner(const DiscreteQLearner& other)
    : impl_(std::make_unique<Impl>(*other.impl_)) {}
DiscreteQLearner& DiscreteQLearner::operator=(const DiscreteQLearner& other) {
  if (this != &other) impl_ = std::make_unique<Impl>(*other.impl_);
  return *this;
}
DiscreteQLearner::DiscreteQLearner(DiscreteQLearner&& other) noexcept = default;
DiscreteQLearner& DiscreteQLearner::operator=(DiscreteQLearner&& other) noexcept = default;

std::vector<double> DiscreteQLearner::choose_action(std::span<const double> state) {
  Impl& m = *impl_;
  m.load_state(state, m.state_buffer, "state");
  const std::size_t a = m.explore(m.net.forward(m.state_buffer, m.ws));
  m.pending_state = m.state_buffer;
  m.pending_action = a;
  m.pending = true;
  return m.config.actions[a];
}

std::vector<double> DiscreteQLearner::best_action(std::span<const double> state) const {
  const Impl& m = *impl_;
  m.query_state.resize(static_cast<Eigen::Index>(m.config.state_dims));
  m.load_state(state, m.query_state, "state");
  Eigen::Index best = 0;
  m.net.forward(m.query_state, m.query_workspace).maxCoeff(&best);
  return m.config.actions[static_cast<std::size_t>(best)];
}

void DiscreteQLearner::reward(double reward, std::span<const double> new_state) {
  Impl& m = *impl_;
  if (!m.pending) {
    throw std::invalid_argument("DiscreteQLearner: reward() called with no action pending; call "
                                "choose_action() first");
  }
  util::check_reward("DiscreteQLearner", reward);
  m.load_state(new_state, m.next_state_buffer, "new_state");
  const auto r = static_cast<Scalar>(reward);
  const double error = m.update(m.pending_state, m.pending_action, r, m.next_state_buffer);
  if (std::isfinite(error)) m.last_error = error;
  m.pending = false;
  ++m.rewards;
  if (!m.config.experience_replay) return;
  m.index_buffer[0] = static_cast<Scalar>(m.pending_action);
  m.replay.push(m.pending_state, m.index_buffer, r, m.next_state_buffer);
  for (std::size_t i = 0; i < m.config.replays_per_reward; ++i) {
    const rl::ExperienceView x = m.replay.at_age(m.rng.below(m.replay.size()));
    m.update(x.state, static_cast<std::size_t>(x.action[0]), x.reward, x.next_state);
  }
}

void DiscreteQLearner::reset() {
  DiscreteQLearnerConfig config = impl_->config;
  impl_ = std::make_unique<Impl>(std::move(config));
}

LearnerStats DiscreteQLearner::stats() const {
  const Impl& m = *impl_;
  LearnerStats s;
  s.uncertainty = m.last_error;
  s.temperature = m.config.exploration == Exploration::boltzmann ? m.config.temperature : 0.0;
  s.hidden_neurons = m.net.hidden_neurons();
  s.actions = m.config.actions.size();
  s.replay_size = m.replay.size();
  s.rewards = m.rewards;
  return s;
}

const DiscreteQLearnerConfig& DiscreteQLearner::config() const { return impl_->config; }

}  // namespace fido
