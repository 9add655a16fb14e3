// Persistence of the whole ControlSystem: save/load, to_bytes/from_bytes (persist/learner_io.h).
// Each persisted field is listed once below, in its place in the file; archive.h says how to add
// or remove one. A loaded learner continues exactly as the saved one would have.
#include <cmath>

#include "fido/control_system.h"
#include "persist/archive.h"
#include "persist/learner_io.h"
#include "persist/model_format.h"
#include "persist/nn_io.h"
#include "persist/replay_io.h"
#include "rl/wire_fit/control_system_impl.h"

namespace fido::persist {

template <class Ar, Persisted<ControlSystemConfig> C>
void serialize(Ar& ar, C& c) {
  ar(c.state_dims, "state_dims");
  ar(c.action_min, "action_min");
  ar(c.action_max, "action_max");
  ar(c.seed, "seed");
  ar(c.hidden_layers, "hidden_layers");
  ar(c.hidden_activation, "hidden_activation");
  ar(c.wires, "wires");
  ar(c.trainer, "trainer");
  ar(c.smoothing, "smoothing");
  ar(c.interpolation_k, "interpolation_k");
  ar(c.learning_rate, "learning_rate");
  ar(c.discount, "discount");
  ar(c.wire_steps, "wire_steps");
  ar(c.wire_step_size, "wire_step_size");
  ar(c.wire_action_step_size, "wire_action_step_size");
  ar(c.network_steps, "network_steps");
  ar(c.adaptive_temperature, "adaptive_temperature");
  ar(c.temperature_scale, "temperature_scale");
  ar(c.temperature_floor, "temperature_floor");
  ar(c.temperature_ceiling, "temperature_ceiling");
  ar(c.fixed_temperature, "fixed_temperature");
  ar(c.random_candidates, "random_candidates");
  ar(c.local_candidates, "local_candidates");
  ar(c.local_spread, "local_spread");
  ar(c.experience_replay, "experience_replay");
  ar(c.replay_capacity, "replay_capacity");
  ar(c.replay_half_life, "replay_half_life");
  ar(c.replay_scale, "replay_scale");
  ar(c.replay_min, "replay_min");
  ar(c.replay_max, "replay_max");
  ar(c.architecture_search, "architecture_search");
  ar(c.architecture_interval, "architecture_interval");
  ar(c.min_hidden, "min_hidden");
  ar(c.max_hidden, "max_hidden");
  ar(c.min_wires, "min_wires");
  ar(c.max_wires, "max_wires");
  ar(c.spsa_gain, "spsa_gain");
  ar(c.spsa_perturbation, "spsa_perturbation");
  ar(c.spsa_sample, "spsa_sample");
  ar(c.spsa_epochs, "spsa_epochs");
  ar(c.spread_initial_wires, "spread_initial_wires");
}

void check_loaded(Reader& ar, const ControlSystemConfig& c) {
  validate_loaded(ar, c);
  // The rest of the file holds the network and the whole replay memory as doubles.
  check_config_fits(ar, c.state_dims, c.hidden_layers, c.initial_wires() * (c.action_dims() + 1),
                    static_cast<double>(c.replay_capacity) *
                        static_cast<double>(2 * c.state_dims + c.action_dims() + 1));
}

namespace {

void check_network(Reader& ar, const nn::Network& net, const ControlSystemConfig& c) {
  const std::size_t stride = c.action_dims() + 1;
  if (net.inputs() != c.state_dims || net.outputs() % stride != 0) {
    ar.fail("the network does not fit the config's state and action sizes");
  }
  const std::size_t wires = net.outputs() / stride;
  if (wires < c.min_wires || wires > c.max_wires) ar.fail("the network's wire count is out of bounds");
  if (net.hidden_layers() != c.hidden_layers.size()) ar.fail("the network's depth does not match the config");
  if (net.output_activation() != nn::Activation::linear || net.hidden_activation() != c.hidden_activation) {
    ar.fail("the network's activations do not match the config");
  }
}

}  // namespace

template <class Ar, Persisted<ControlSystem::Impl> M>
void serialize_state(Ar& ar, M& m) {
  const ControlSystemConfig& c = m.config;
  ar(m.rng, "random generator");
  ar(m.model.network(), "network");
  if constexpr (Ar::loading) check_network(ar, m.model.network(), c);
  serialize_trainer_state(ar, m.model.trainer(), m.model.network());
  ar(m.model.sensitivity_sum(), "pruning statistics");
  ar(m.model.period_start(), "pruning statistics");
  if constexpr (Ar::loading) {
    const nn::Parameters& shape = m.model.network().parameters();
    ar.require(m.model.sensitivity_sum().same_shape(shape) && m.model.period_start().same_shape(shape),
               "pruning statistics do not match the network's shape");
  }
  serialize_replay(ar, m.replay, {c.state_dims, c.action_dims(), c.replay_capacity});

  double hidden = 0, wires = 0;
  std::uint64_t iteration = 0;
  ar.staged(m.search.hidden(), hidden, "architecture state");
  ar.staged(m.search.wires(), wires, "architecture state");
  ar.staged(m.search.iteration(), iteration, "architecture iteration");
  if constexpr (Ar::loading) {
    ar.require_finite(hidden, "architecture state");
    ar.require_finite(wires, "architecture state");
    m.search.restore(hidden, wires, iteration);
  }

  ar(m.uncertainty, "uncertainty");
  ar(m.temperature, "temperature");
  ar.require_finite(m.uncertainty, "uncertainty");
  ar.require_finite(m.temperature, "temperature");
  ar.require(m.uncertainty >= 0 && m.temperature > 0, "uncertainty or temperature out of range");
  ar(m.rewards, "reward count");
  ar(m.architecture_changes, "architecture change count");
  ar(m.pending, "pending flag");
  ar(m.pending_state, "pending state");
  ar(m.pending_action, "pending action");
  ar.require(m.pending_state.size() == static_cast<Eigen::Index>(c.state_dims) &&
                 m.pending_action.size() == static_cast<Eigen::Index>(c.action_dims()),
             "the pending action does not fit the config");
}

}  // namespace fido::persist

namespace fido {

std::vector<std::uint8_t> ControlSystem::to_bytes() const {
  return persist::encode_model(persist::ModelKind::control_system, *impl_);
}

ControlSystem ControlSystem::decode(std::span<const std::uint8_t> bytes, const std::string& source) {
  return ControlSystem(persist::decode_model<Impl>(bytes, persist::ModelKind::control_system, source));
}

ControlSystem ControlSystem::from_bytes(std::span<const std::uint8_t> bytes) {
  return decode(bytes, "<memory>");
}

#if !defined(FIDO_NO_FILESYSTEM)
void ControlSystem::save(const std::filesystem::path& file) const {
  persist::write_file_atomically(file, to_bytes());
}

ControlSystem ControlSystem::load(const std::filesystem::path& file) {
  return decode(persist::read_file(file), file.string());
}
#endif

}  // namespace fido
