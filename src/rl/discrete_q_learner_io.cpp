// Persistence of the whole DiscreteQLearner, in the same container as ControlSystem.
#include <stdexcept>

#include "fido/discrete_q_learner.h"
#include "persist/byte_io.h"
#include "persist/model_format.h"
#include "persist/nn_io.h"
#include "persist/replay_io.h"
#include "rl/discrete_q_learner_impl.h"

namespace fido {
namespace {

using persist::ByteReader;
using persist::ByteWriter;

void write_config(ByteWriter& w, const DiscreteQLearnerConfig& c) {
  w.size(c.state_dims);
  w.size(c.actions.size());
  for (const auto& a : c.actions) w.doubles(a);
  w.u64(c.seed);
  w.sizes(c.hidden_layers);
  w.u8(static_cast<std::uint8_t>(c.hidden_activation));
  persist::write_trainer_config(w, c.trainer);
  w.f64(c.learning_rate);
  w.f64(c.discount);
  w.size(c.network_steps);
  w.u8(static_cast<std::uint8_t>(c.exploration));
  w.f64(c.temperature);
  w.f64(c.epsilon);
  w.boolean(c.experience_replay);
  w.size(c.replay_capacity);
  w.size(c.replays_per_reward);
}

DiscreteQLearnerConfig read_config(ByteReader& r) {
  DiscreteQLearnerConfig c;
  c.state_dims = r.size();
  c.actions.resize(r.count(8, "actions"));
  for (auto& a : c.actions) a = r.doubles("action");
  c.seed = r.u64();
  c.hidden_layers = r.sizes("hidden_layers");
  c.hidden_activation = persist::read_activation(r);
  c.trainer = persist::read_trainer_config(r);
  c.learning_rate = r.f64();
  c.discount = r.f64();
  c.network_steps = r.size();
  c.exploration = static_cast<Exploration>(r.u8());
  c.temperature = r.f64();
  c.epsilon = r.f64();
  c.experience_replay = r.boolean();
  c.replay_capacity = r.size();
  c.replays_per_reward = r.size();
  try {
    c.validate();
  } catch (const std::invalid_argument& e) {
    r.fail(std::string("invalid config: ") + e.what());
  }
  // The file still holds the network and the replay memory as doubles: bound the sizes by it.
  persist::check_config_fits(r, c.state_dims, c.hidden_layers, c.actions.size(),
                             static_cast<double>(c.replay_capacity) *
                                 static_cast<double>(2 * c.state_dims + 2));
  return c;
}

void write_payload(ByteWriter& w, const DiscreteQLearner::Impl& m) {
  write_config(w, m.config);
  for (std::uint64_t word : m.rng.state()) w.u64(word);
  persist::write_network(w, m.net);
  persist::write_trainer_state(w, m.trainer);
  persist::write_replay(w, m.replay);
  w.u64(m.rewards);
  w.f64(m.last_error);
  w.boolean(m.pending);
  w.vector(m.pending_state);
  w.size(m.pending_action);
}

std::unique_ptr<DiscreteQLearner::Impl> read_payload(ByteReader& r) {
  auto m = std::make_unique<DiscreteQLearner::Impl>(read_config(r));
  const DiscreteQLearnerConfig& c = m->config;
  Rng::State state;
  for (auto& word : state) word = r.u64();
  if (state == Rng::State{}) r.fail("corrupted: the random generator's state is all zero");
  m->rng.set_state(state);
  nn::Network net = persist::read_network(r);
  if (net.inputs() != c.state_dims || net.outputs() != c.actions.size() ||
      net.hidden_layers() != c.hidden_layers.size() ||
      net.output_activation() != nn::Activation::linear ||
      net.hidden_activation() != c.hidden_activation) {
    r.fail("the network does not fit the config");
  }
  for (std::size_t l = 0; l < c.hidden_layers.size(); ++l) {
    if (net.hidden_width(l) != c.hidden_layers[l]) r.fail("the network does not fit the config");
  }
  m->net = std::move(net);
  persist::read_trainer_state(r, m->trainer, m->net);
  persist::read_replay(r, m->replay, c.state_dims, 1, c.replay_capacity);
  for (std::size_t age = 0; age < m->replay.size(); ++age) {
    const double a = static_cast<double>(m->replay.at_age(age).action[0]);
    if (!(a >= 0 && a < static_cast<double>(c.actions.size())) || a != static_cast<double>(static_cast<std::size_t>(a))) {
      r.fail("the replay memory names an action that does not exist");
    }
  }
  m->rewards = r.u64();
  m->last_error = r.finite_f64("last error");
  m->pending = r.boolean();
  m->pending_state = r.vector("pending state");
  m->pending_action = r.size();
  if (m->pending_state.size() != static_cast<Eigen::Index>(c.state_dims) ||
      m->pending_action >= c.actions.size()) {
    r.fail("the pending action does not fit the config");
  }
  r.expect_end();
  return m;
}

}  // namespace

std::vector<std::uint8_t> DiscreteQLearner::to_bytes() const {
  std::vector<std::uint8_t> payload;
  ByteWriter w(payload);
  write_payload(w, *impl_);
  return persist::frame_model(persist::ModelKind::discrete_q_learner, payload);
}

DiscreteQLearner DiscreteQLearner::decode(std::span<const std::uint8_t> bytes, const std::string& source) {
  ByteReader r(persist::unframe_model(bytes, persist::ModelKind::discrete_q_learner, source), source);
  return DiscreteQLearner(read_payload(r));
}

DiscreteQLearner DiscreteQLearner::from_bytes(std::span<const std::uint8_t> bytes) {
  return decode(bytes, "<memory>");
}

#if !defined(FIDO_NO_FILESYSTEM)
void DiscreteQLearner::save(const std::filesystem::path& file) const {
  persist::write_file_atomically(file, to_bytes());
}

DiscreteQLearner DiscreteQLearner::load(const std::filesystem::path& file) {
  return decode(persist::read_file(file), file.string());
}

#endif

}  // namespace fido
