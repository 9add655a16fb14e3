#include "persist/replay_io.h"

namespace fido::persist {

void restore_replay(Reader& ar, rl::ReplayMemory& memory, const ReplayShape& shape, Matrix states,
                    Matrix actions, Vector rewards, Matrix next_states, std::size_t size,
                    std::size_t head) {
  if (states.rows() != static_cast<Eigen::Index>(shape.state_dims) ||
      actions.rows() != static_cast<Eigen::Index>(shape.action_dims) ||
      rewards.size() != static_cast<Eigen::Index>(shape.capacity) ||
      !memory.restore(std::move(states), std::move(actions), std::move(rewards),
                      std::move(next_states), size, head)) {
    ar.fail("the replay memory does not fit the config");
  }
}

void check_config_fits(Reader& ar, std::size_t inputs, std::span<const std::size_t> hidden,
                       std::size_t outputs, double other_doubles) {
  double weights = 0, fan_in = static_cast<double>(inputs);
  for (std::size_t width : hidden) {
    weights += fan_in * static_cast<double>(width);
    fan_in = static_cast<double>(width);
  }
  weights += fan_in * static_cast<double>(outputs);
  const double doubles_left = static_cast<double>(ar.bytes().remaining()) / 8.0;
  if (weights > doubles_left || other_doubles > doubles_left) {
    ar.fail("truncated: the config describes a model larger than the file");
  }
}

}  // namespace fido::persist
