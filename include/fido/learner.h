// The interface both learners implement: Fido's ControlSystem and the DiscreteQLearner baseline.
//
// A robot program calls choose_action() with what its sensors read, acts, and then calls reward()
// with how good that was and what the sensors read afterwards. best_action() is the greedy policy,
// for running a trained model and for evaluating one: it changes nothing.
//
// States and actions are plain doubles. Pass a std::vector, a std::span or a braced list:
//   learner.choose_action(sensors);            learner.choose_action({0.5, 0.2});
//
// Bad calls (wrong state size, NaN or infinity, reward() with no action pending) throw
// std::invalid_argument and leave the learner unchanged. A learner is not thread-safe: serialise
// all calls on one object. The library never prints; what a user may want to show is in stats().
#pragma once

#include <cstddef>
#include <cstdint>
#include <initializer_list>
#include <span>
#include <vector>

namespace fido {

// The largest reward magnitude a learner accepts. The training app sends [-1, 1] and the benchmark
// tasks scale their rewards to about that range; anything beyond 1e6 is a bug in the caller, and
// taking it would push the network's squared errors towards overflow.
inline constexpr double kMaxRewardMagnitude = 1e6;

// The most state or action dimensions a learner accepts.
inline constexpr std::size_t kMaxDimensions = 65536;

// A snapshot of a learner's internals for displays and benchmarks.
struct LearnerStats {
  double uncertainty = 0.0;  // paper §3.2: mean squared change of the wires at the last reward
  double temperature = 0.0;  // Eq. 7 exploration temperature now in use
  std::size_t hidden_neurons = 0;
  std::size_t wires = 0;        // ControlSystem: wires; DiscreteQLearner: 0
  std::size_t actions = 0;      // DiscreteQLearner: discrete actions; ControlSystem: 0
  std::size_t replay_size = 0;  // experiences held in replay memory
  std::uint64_t rewards = 0;    // reward() calls applied since construction or reset()
  std::uint64_t architecture_changes = 0;  // architecture-search steps that changed the model
};

class Learner {
 public:
  virtual ~Learner() = default;

  // Picks an exploring action for `state` and remembers it for the next reward(). The result lies
  // inside the action box (ControlSystem) or is one of the discrete actions (DiscreteQLearner).
  virtual std::vector<double> choose_action(std::span<const double> state) = 0;
  // The greedy action for `state`; changes nothing.
  virtual std::vector<double> best_action(std::span<const double> state) const = 0;
  // Reinforces the action last returned by choose_action() with `reward` (finite, with
  // |reward| <= kMaxRewardMagnitude; the training app sends [-1, 1]); `new_state` is what the
  // sensors read after the action.
  virtual void reward(double reward, std::span<const double> new_state) = 0;
  // Forgets everything learned; keeps the config. Afterwards it behaves as newly constructed.
  virtual void reset() = 0;

  virtual LearnerStats stats() const = 0;

  // Braced-list conveniences: std::span does not bind to {0.5, 0.2}. Derived classes re-export
  // them with `using Learner::choose_action;` (and the same for the others).
  std::vector<double> choose_action(std::initializer_list<double> state) {
    return choose_action(std::span<const double>(state.begin(), state.size()));
  }
  std::vector<double> best_action(std::initializer_list<double> state) const {
    return best_action(std::span<const double>(state.begin(), state.size()));
  }
  void reward(double reward_value, std::initializer_list<double> new_state) {
    reward(reward_value, std::span<const double>(new_state.begin(), new_state.size()));
  }
};

}  // namespace fido
