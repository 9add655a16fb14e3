// Persistence of the whole ControlSystem: save/load, to_bytes/from_bytes.
//
// Payload (inside the container of persist/model_format.h), in order: the config; the RNG state;
// the network; the trainer state; the Eq. 10 statistics; the replay memory; the SPSA iterate;
// uncertainty, temperature, counters; the pending action. A loaded learner therefore continues
// exactly as the saved one would have.
#include <stdexcept>

#include "fido/control_system.h"
#include "fido/errors.h"
#include "persist/byte_io.h"
#include "persist/model_format.h"
#include "persist/nn_io.h"
#include "persist/replay_io.h"
#include "rl/control_system_impl.h"

namespace fido {
namespace {

using persist::ByteReader;
using persist::ByteWriter;

void write_config(ByteWriter& w, const ControlSystemConfig& c) {
  w.size(c.state_dims);
  w.doubles(c.action_min);
  w.doubles(c.action_max);
  w.u64(c.seed);
  w.sizes(c.hidden_layers);
  w.u8(static_cast<std::uint8_t>(c.hidden_activation));
  w.size(c.wires);
  persist::write_trainer_config(w, c.trainer);
  for (double v : {c.smoothing, c.interpolation_k, c.learning_rate, c.discount}) w.f64(v);
  w.size(c.wire_steps);
  w.f64(c.wire_step_size);
  w.f64(c.wire_action_step_size);
  w.size(c.network_steps);
  w.boolean(c.adaptive_temperature);
  for (double v : {c.temperature_scale, c.temperature_floor, c.temperature_ceiling, c.fixed_temperature}) {
    w.f64(v);
  }
  w.size(c.random_candidates);
  w.size(c.local_candidates);
  w.f64(c.local_spread);
  w.boolean(c.experience_replay);
  w.size(c.replay_capacity);
  w.f64(c.replay_half_life);
  w.f64(c.replay_scale);
  w.size(c.replay_min);
  w.size(c.replay_max);
  w.boolean(c.architecture_search);
  w.size(c.architecture_interval);
  for (std::size_t v : {c.min_hidden, c.max_hidden, c.min_wires, c.max_wires}) w.size(v);
  w.f64(c.spsa_gain);
  w.f64(c.spsa_perturbation);
  w.size(c.spsa_sample);
  w.size(c.spsa_epochs);
  w.boolean(c.spread_initial_wires);
}

ControlSystemConfig read_config(ByteReader& r) {
  ControlSystemConfig c;
  c.state_dims = r.size();
  c.action_min = r.doubles("action_min");
  c.action_max = r.doubles("action_max");
  c.seed = r.u64();
  c.hidden_layers = r.sizes("hidden_layers");
  c.hidden_activation = persist::read_activation(r);
  c.wires = r.size();
  c.trainer = persist::read_trainer_config(r);
  c.smoothing = r.f64();
  c.interpolation_k = r.f64();
  c.learning_rate = r.f64();
  c.discount = r.f64();
  c.wire_steps = r.size();
  c.wire_step_size = r.f64();
  c.wire_action_step_size = r.f64();
  c.network_steps = r.size();
  c.adaptive_temperature = r.boolean();
  c.temperature_scale = r.f64();
  c.temperature_floor = r.f64();
  c.temperature_ceiling = r.f64();
  c.fixed_temperature = r.f64();
  c.random_candidates = r.size();
  c.local_candidates = r.size();
  c.local_spread = r.f64();
  c.experience_replay = r.boolean();
  c.replay_capacity = r.size();
  c.replay_half_life = r.f64();
  c.replay_scale = r.f64();
  c.replay_min = r.size();
  c.replay_max = r.size();
  c.architecture_search = r.boolean();
  c.architecture_interval = r.size();
  c.min_hidden = r.size();
  c.max_hidden = r.size();
  c.min_wires = r.size();
  c.max_wires = r.size();
  c.spsa_gain = r.f64();
  c.spsa_perturbation = r.f64();
  c.spsa_sample = r.size();
  c.spsa_epochs = r.size();
  c.spread_initial_wires = r.boolean();
  try {
    c.validate();
  } catch (const std::invalid_argument& e) {
    r.fail(std::string("invalid config: ") + e.what());
  }
  // The rest of the file holds the network and the whole replay memory as doubles.
  persist::check_config_fits(r, c.state_dims, c.hidden_layers, c.initial_wires() * (c.action_dims() + 1),
                             static_cast<double>(c.replay_capacity) *
                                 static_cast<double>(2 * c.state_dims + c.action_dims() + 1));
  return c;
}

void write_payload(ByteWriter& w, const ControlSystem::Impl& m) {
  write_config(w, m.config);
  for (std::uint64_t word : m.rng.state()) w.u64(word);
  persist::write_network(w, m.model.network());
  persist::write_trainer_state(w, m.model.trainer());
  persist::write_parameters(w, m.model.sensitivity_sum());
  persist::write_parameters(w, m.model.period_start());
  persist::write_replay(w, m.replay);
  w.f64(m.search.hidden());
  w.f64(m.search.wires());
  w.u64(m.search.iteration());
  w.f64(m.uncertainty);
  w.f64(m.temperature);
  w.u64(m.rewards);
  w.u64(m.architecture_changes);
  w.boolean(m.pending);
  w.vector(m.pending_state);
  w.vector(m.pending_action);
}

void check_network(ByteReader& r, const nn::Network& net, const ControlSystemConfig& c) {
  const std::size_t stride = c.action_dims() + 1;
  if (net.inputs() != c.state_dims || net.outputs() % stride != 0) {
    r.fail("the network does not fit the config's state and action sizes");
  }
  const std::size_t wires = net.outputs() / stride;
  if (wires < c.min_wires || wires > c.max_wires) r.fail("the network's wire count is out of bounds");
  if (net.hidden_layers() != c.hidden_layers.size()) r.fail("the network's depth does not match the config");
  if (net.output_activation() != nn::Activation::linear || net.hidden_activation() != c.hidden_activation) {
    r.fail("the network's activations do not match the config");
  }
}

std::unique_ptr<ControlSystem::Impl> read_payload(ByteReader& r) {
  auto m = std::make_unique<ControlSystem::Impl>(read_config(r));
  const ControlSystemConfig& c = m->config;
  Rng::State state;
  for (auto& word : state) word = r.u64();
  if (state == Rng::State{}) r.fail("corrupted: the random generator's state is all zero");
  m->rng.set_state(state);

  nn::Network net = persist::read_network(r);
  check_network(r, net, c);
  m->model.network() = std::move(net);
  persist::read_trainer_state(r, m->model.trainer(), m->model.network());
  nn::Parameters sum = persist::read_parameters(r, "pruning statistics");
  nn::Parameters start = persist::read_parameters(r, "pruning statistics");
  if (!sum.same_shape(m->model.network().parameters()) ||
      !start.same_shape(m->model.network().parameters())) {
    r.fail("pruning statistics do not match the network's shape");
  }
  m->model.sensitivity_sum() = std::move(sum);
  m->model.period_start() = std::move(start);

  persist::read_replay(r, m->replay, c.state_dims, c.action_dims(), c.replay_capacity);
  const double hidden = r.finite_f64("architecture state");
  const double wires = r.finite_f64("architecture state");
  m->search.restore(hidden, wires, r.u64());
  m->uncertainty = r.finite_f64("uncertainty");
  m->temperature = r.finite_f64("temperature");
  if (m->uncertainty < 0 || m->temperature <= 0) r.fail("uncertainty or temperature out of range");
  m->rewards = r.u64();
  m->architecture_changes = r.u64();
  m->pending = r.boolean();
  m->pending_state = r.vector("pending state");
  m->pending_action = r.vector("pending action");
  if (m->pending_state.size() != static_cast<Eigen::Index>(c.state_dims) ||
      m->pending_action.size() != static_cast<Eigen::Index>(c.action_dims())) {
    r.fail("the pending action does not fit the config");
  }
  r.expect_end();
  return m;
}

}  // namespace

std::vector<std::uint8_t> ControlSystem::to_bytes() const {
  // A counting pass sizes the buffer exactly and the payload is framed in place, so the peak heap
  // is the learner plus its bytes: what a microcontroller's budget must hold
  // (docs/small-hardware.md), not a payload, its copy and the payload's geometric growth.
  ByteWriter counter;
  write_payload(counter, *impl_);
  std::vector<std::uint8_t> bytes;
  bytes.reserve(persist::kFrameHeaderBytes + counter.written() + persist::kFrameTrailerBytes);
  bytes.resize(persist::kFrameHeaderBytes);
  ByteWriter w(bytes);
  write_payload(w, *impl_);
  persist::frame_model_in_place(persist::ModelKind::control_system, bytes);
  return bytes;
}

ControlSystem ControlSystem::decode(std::span<const std::uint8_t> bytes, const std::string& source) {
  ByteReader r(persist::unframe_model(bytes, persist::ModelKind::control_system, source), source);
  return ControlSystem(read_payload(r));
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
