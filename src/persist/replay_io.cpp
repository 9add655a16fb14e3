#include "persist/replay_io.h"

namespace fido::persist {

void write_replay(ByteWriter& w, const rl::ReplayMemory& memory) {
  w.size(memory.size());
  w.size(memory.head());
  w.matrix(memory.states());
  w.matrix(memory.actions());
  w.vector(memory.rewards());
  w.matrix(memory.next_states());
}

void read_replay(ByteReader& r, rl::ReplayMemory& memory, std::size_t state_dims,
                 std::size_t action_dims, std::size_t capacity) {
  const std::size_t size = r.size();
  const std::size_t head = r.size();
  Matrix states = r.matrix("replay states");
  Matrix actions = r.matrix("replay actions");
  Vector rewards = r.vector("replay rewards");
  Matrix next_states = r.matrix("replay next states");
  if (states.rows() != static_cast<Eigen::Index>(state_dims) ||
      actions.rows() != static_cast<Eigen::Index>(action_dims) ||
      rewards.size() != static_cast<Eigen::Index>(capacity) ||
      !memory.restore(std::move(states), std::move(actions), std::move(rewards),
                      std::move(next_states), size, head)) {
    r.fail("the replay memory does not fit the config");
  }
}

void check_config_fits(ByteReader& r, std::size_t inputs, std::span<const std::size_t> hidden,
                       std::size_t outputs, double other_doubles) {
  double weights = 0, fan_in = static_cast<double>(inputs);
  for (std::size_t width : hidden) {
    weights += fan_in * static_cast<double>(width);
    fan_in = static_cast<double>(width);
  }
  weights += fan_in * static_cast<double>(outputs);
  const double doubles_left = static_cast<double>(r.remaining()) / 8.0;
  if (weights > doubles_left || other_doubles > doubles_left) {
    r.fail("truncated: the config describes a model larger than the file");
  }
}

}  // namespace fido::persist
