#include "fido/control_system.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "rl/wire_fit/control_system_impl.h"
#include "util/checks.h"

namespace fido {
namespace {

rl::ModelShape model_shape(const ControlSystemConfig& c) {
  rl::ModelShape s;
  s.state_dims = c.state_dims;
  s.action_dims = c.action_dims();
  s.wires = c.initial_wires();
  s.hidden = c.hidden_layers;
  s.hidden_activation = c.hidden_activation;
  return s;
}

rl::QUpdateConfig update_config(const ControlSystemConfig& c) {
  rl::QUpdateConfig u;
  u.learning_rate = static_cast<Scalar>(c.learning_rate);
  u.discount = static_cast<Scalar>(c.discount);
  u.wire_steps = c.wire_steps;
  u.wire_step_size = static_cast<Scalar>(c.wire_step_size);
  u.wire_action_step_size = static_cast<Scalar>(c.wire_action_step_size);
  u.network_steps = c.network_steps;
  return u;
}

const ControlSystemConfig& validated(const ControlSystemConfig& c) {
  c.validate();
  return c;
}

}  // namespace

ControlSystem::Impl::Impl(ControlSystemConfig cfg)
    : config(std::move(validated(cfg))),
      rng(config.seed),
      model(model_shape(config), config.trainer, rl::WireFitter(config.smoothing, config.interpolation_k),
            update_config(config), config.spread_initial_wires, rng),
      replay(config.replay_capacity, config.state_dims, config.action_dims()),
      search(config.hidden_layers.empty() ? 0.0 : static_cast<double>(config.hidden_layers.front()),
             static_cast<double>(config.initial_wires())) {
  const auto dims = static_cast<Eigen::Index>(config.action_dims());
  for (std::size_t d = 0; d < config.action_dims(); ++d) {
    action_centre.push_back(config.action_max[d] / 2 + config.action_min[d] / 2);
    action_half_width.push_back(config.action_max[d] / 2 - config.action_min[d] / 2);
  }
  candidates.random = config.random_candidates;
  candidates.local = config.local_candidates;
  candidates.local_spread = static_cast<Scalar>(config.local_spread);
  spsa.min_hidden = config.min_hidden;
  spsa.max_hidden = config.max_hidden;
  spsa.min_wires = config.min_wires;
  spsa.max_wires = config.max_wires;
  spsa.gain = config.spsa_gain;
  spsa.perturbation = config.spsa_perturbation;
  spsa.sample = config.spsa_sample;
  spsa.epochs = config.spsa_epochs;
  pending_state = Vector::Zero(static_cast<Eigen::Index>(config.state_dims));
  pending_action = Vector::Zero(dims);
  state_buffer = pending_state;
  next_state_buffer = pending_state;
  experience_state = pending_state;
  experience_action = pending_action;
  query_state = pending_state;
  query_action = pending_action;
  refresh_temperature();
}

void ControlSystem::Impl::refresh_temperature() {
  // §3.3: T proportional to the uncertainty, kept between a floor (continued exploration, so the
  // robot can be retrained) and a ceiling; or the paper's constant when not adaptive.
  temperature = config.adaptive_temperature
                    ? std::clamp(config.temperature_scale * uncertainty, config.temperature_floor,
                                 config.temperature_ceiling)
                    : config.fixed_temperature;
}

std::vector<double> ControlSystem::Impl::denormalise(const Vector& action) const {
  std::vector<double> out(static_cast<std::size_t>(action.size()));
  for (Eigen::Index d = 0; d < action.size(); ++d) {
    // A model that has diverged must still command something inside the box: the centre.
    const auto i = static_cast<std::size_t>(d);
    const double unit = std::isfinite(action[d]) ? static_cast<double>(action[d]) : 0.0;
    const double a = action_centre[i] + unit * action_half_width[i];
    out[i] = std::clamp(a, config.action_min[i], config.action_max[i]);
  }
  return out;
}

void ControlSystem::Impl::load_state(std::span<const double> state, Vector& into,
                                     const char* what) const {
  util::copy_finite_state("ControlSystem", what, state, config.state_dims, into);
}

void ControlSystem::Impl::load_action(std::span<const double> action, Vector& into) const {
  util::copy_finite_state("ControlSystem", "action", action, config.action_dims(), into);
  for (std::size_t i = 0; i < action.size(); ++i) {
    const double a = std::clamp(action[i], config.action_min[i], config.action_max[i]);
    into[static_cast<Eigen::Index>(i)] =
        static_cast<Scalar>((a - action_centre[i]) / action_half_width[i]);
  }
}

std::size_t ControlSystem::Impl::replays_for_uncertainty() const {
  // §3.4: the number of replayed experiences is inversely proportional to the uncertainty.
  if (!(uncertainty > 0)) return config.replay_max;  // also catches NaN
  const double wanted = config.replay_scale / uncertainty;
  return static_cast<std::size_t>(std::clamp(wanted, static_cast<double>(config.replay_min),
                                             static_cast<double>(config.replay_max)));
}

void ControlSystem::Impl::replay_experiences() {
  const std::size_t count = replays_for_uncertainty();
  for (std::size_t i = 0; i < count; ++i) {
    const rl::ExperienceView x = replay.at_age(replay.sample_age(rng, config.replay_half_life));
    model.update(x.state, x.action, x.reward, x.next_state);
  }
}

ControlSystem::ControlSystem(ControlSystemConfig config)
    : impl_(std::make_unique<Impl>(std::move(config))) {}
ControlSystem::ControlSystem(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
ControlSystem::~ControlSystem() = default;
ControlSystem::ControlSystem(const ControlSystem& other)
    : impl_(std::make_unique<Impl>(*other.impl_)) {}
ControlSystem& ControlSystem::operator=(const ControlSystem& other) {
  if (this != &other) impl_ = std::make_unique<Impl>(*other.impl_);
  return *this;
}
ControlSystem::ControlSystem(ControlSystem&& other) noexcept = default;
ControlSystem& ControlSystem::operator=(ControlSystem&& other) noexcept = default;

std::vector<double> ControlSystem::choose_action(std::span<const double> state) {
  Impl& m = *impl_;
  m.load_state(state, m.state_buffer, "state");
  const auto wires = m.model.wires(m.state_buffer, m.query_workspace);
  const Vector& action = m.selector.select(wires, m.model.fitter(),
                                           static_cast<Scalar>(m.temperature), m.candidates, m.rng);
  m.pending_state = m.state_buffer;
  m.pending_action = action;
  m.pending = true;
  return m.denormalise(action);
}

std::vector<double> ControlSystem::best_action(std::span<const double> state) const {
  const Impl& m = *impl_;
  m.load_state(state, m.query_state, "state");
  const auto wires = m.model.wires(m.query_state, m.query_workspace);
  rl::greedy_action(wires, m.query_action);
  return m.denormalise(m.query_action);
}

void ControlSystem::reward(double reward, std::span<const double> new_state) {
  Impl& m = *impl_;
  if (!m.pending) {
    throw std::invalid_argument("ControlSystem: reward() called with no action pending; call "
                                "choose_action() first");
  }
  util::check_reward("ControlSystem", reward);
  m.load_state(new_state, m.next_state_buffer, "new_state");
  m.pending = false;
  m.learn_from(m.pending_state, m.pending_action, static_cast<Scalar>(reward));
}

void ControlSystem::learn(std::span<const double> state, std::span<const double> action,
                          double reward, std::span<const double> new_state) {
  Impl& m = *impl_;
  m.load_state(state, m.experience_state, "state");
  m.load_action(action, m.experience_action);
  util::check_reward("ControlSystem", reward);
  m.load_state(new_state, m.next_state_buffer, "new_state");
  m.learn_from(m.experience_state, m.experience_action, static_cast<Scalar>(reward));
}

void ControlSystem::Impl::learn_from(const Vector& state, const Vector& action, Scalar r) {
  const double change = model.update(state, action, r, next_state_buffer);
  if (std::isfinite(change)) {  // a skipped update leaves the uncertainty as it was
    uncertainty = change;
    refresh_temperature();
  }
  ++rewards;
  if (config.experience_replay) {
    replay.push(state, action, r, next_state_buffer);
    replay_experiences();
  } else if (config.architecture_search) {
    replay.push(state, action, r, next_state_buffer);  // J's sample
  }
  if (config.architecture_search && rewards % config.architecture_interval == 0) {
    architecture_step();
  }
}

bool ControlSystem::Impl::architecture_step() {
  const bool changed = search.step(model, replay, rng, spsa);
  if (changed) ++architecture_changes;
  return changed;
}

bool ControlSystem::adapt_architecture() { return impl_->architecture_step(); }

void ControlSystem::reset() {
  ControlSystemConfig config = impl_->config;
  impl_ = std::make_unique<Impl>(std::move(config));
}

LearnerStats ControlSystem::stats() const {
  const Impl& m = *impl_;
  LearnerStats s;
  s.uncertainty = m.uncertainty;
  s.temperature = m.temperature;
  s.hidden_neurons = m.model.network().hidden_neurons();
  s.wires = m.model.wire_count();
  s.replay_size = m.replay.size();
  s.rewards = m.rewards;
  s.architecture_changes = m.architecture_changes;
  return s;
}

double ControlSystem::uncertainty() const { return impl_->uncertainty; }
double ControlSystem::temperature() const { return impl_->temperature; }
const ControlSystemConfig& ControlSystem::config() const { return impl_->config; }

}  // namespace fido
