// Persistence of the whole DiscreteQLearner, in the same container as ControlSystem
// (persist/learner_io.h). Each persisted field is listed once below; archive.h says how to add or
// remove one.
#include "fido/discrete_q_learner.h"
#include "persist/archive.h"
#include "persist/learner_io.h"
#include "persist/model_format.h"
#include "persist/nn_io.h"
#include "persist/replay_io.h"
#include "rl/discrete/discrete_q_learner_impl.h"

namespace fido::persist {

template <class Ar, Persisted<DiscreteQLearnerConfig> C>
void serialize(Ar& ar, C& c) {
  ar(c.state_dims, "state_dims");
  ar(c.actions, "actions");
  ar(c.seed, "seed");
  ar(c.hidden_layers, "hidden_layers");
  ar(c.hidden_activation, "hidden_activation");
  ar(c.trainer, "trainer");
  ar(c.learning_rate, "learning_rate");
  ar(c.discount, "discount");
  ar(c.network_steps, "network_steps");
  ar(c.exploration, "exploration");
  ar(c.temperature, "temperature");
  ar(c.epsilon, "epsilon");
  ar(c.experience_replay, "experience_replay");
  ar(c.replay_capacity, "replay_capacity");
  ar(c.replays_per_reward, "replays_per_reward");
}

void check_loaded(Reader& ar, const DiscreteQLearnerConfig& c) {
  validate_loaded(ar, c);
  // The file still holds the network and the replay memory as doubles: bound the sizes by it.
  check_config_fits(ar, c.state_dims, c.hidden_layers, c.actions.size(),
                    static_cast<double>(c.replay_capacity) * static_cast<double>(2 * c.state_dims + 2));
}

namespace {

void check_network(Reader& ar, const nn::Network& net, const DiscreteQLearnerConfig& c) {
  bool fits = net.inputs() == c.state_dims && net.outputs() == c.actions.size() &&
              net.hidden_layers() == c.hidden_layers.size() &&
              net.output_activation() == nn::Activation::linear &&
              net.hidden_activation() == c.hidden_activation;
  for (std::size_t l = 0; fits && l < c.hidden_layers.size(); ++l) {
    fits = net.hidden_width(l) == c.hidden_layers[l];
  }
  if (!fits) ar.fail("the network does not fit the config");
}

// The replay memory's "action" column holds action indices.
void check_replayed_actions(Reader& ar, const rl::ReplayMemory& replay, std::size_t actions) {
  for (std::size_t age = 0; age < replay.size(); ++age) {
    const double a = static_cast<double>(replay.at_age(age).action[0]);
    if (!(a >= 0 && a < static_cast<double>(actions)) ||
        a != static_cast<double>(static_cast<std::size_t>(a))) {
      ar.fail("the replay memory names an action that does not exist");
    }
  }
}

}  // namespace

template <class Ar, Persisted<DiscreteQLearner::Impl> M>
void serialize_state(Ar& ar, M& m) {
  const DiscreteQLearnerConfig& c = m.config;
  ar(m.rng, "random generator");
  ar(m.net, "network");
  if constexpr (Ar::loading) check_network(ar, m.net, c);
  serialize_trainer_state(ar, m.trainer, m.net);
  serialize_replay(ar, m.replay, {c.state_dims, 1, c.replay_capacity});
  if constexpr (Ar::loading) check_replayed_actions(ar, m.replay, c.actions.size());
  ar(m.rewards, "reward count");
  ar(m.last_error, "last error");
  ar.require_finite(m.last_error, "last error");
  ar(m.pending, "pending flag");
  ar(m.pending_state, "pending state");
  ar(m.pending_action, "pending action");
  ar.require(m.pending_state.size() == static_cast<Eigen::Index>(c.state_dims) &&
                 m.pending_action < c.actions.size(),
             "the pending action does not fit the config");
}

}  // namespace fido::persist

namespace fido {

std::vector<std::uint8_t> DiscreteQLearner::to_bytes() const {
  return persist::encode_model(persist::ModelKind::discrete_q_learner, *impl_);
}

DiscreteQLearner DiscreteQLearner::decode(std::span<const std::uint8_t> bytes, const std::string& source) {
  return DiscreteQLearner(persist::decode_model<Impl>(bytes, persist::ModelKind::discrete_q_learner, source));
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
