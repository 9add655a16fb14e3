// The baseline: discrete Q-learning with a neural network (the paper's "industry standard",
// §2.4, §5.1.2). The network outputs one Q-value per discrete action and is trained with the same
// Trainer as Fido. Exploration is Boltzmann or ε-greedy; experience replay is optional. It is
// meant to be an honest competitor, so it gets the same care as Fido.
//
// Not thread-safe. Copying clones the learner; moving is cheap.
#pragma once

#include <cstddef>
#include <cstdint>
#if !defined(FIDO_NO_FILESYSTEM)
#include <filesystem>
#endif
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "fido/learner.h"
#include "fido/nn/activation.h"
#include "fido/nn/trainer.h"

namespace fido {

enum class Exploration : std::uint8_t { boltzmann = 0, epsilon_greedy = 1 };

struct DiscreteQLearnerConfig {
  std::size_t state_dims = 0;
  std::vector<std::vector<double>> actions;  // the discrete action set; all the same size
  std::uint64_t seed = 0;

  std::vector<std::size_t> hidden_layers = {12};
  nn::Activation hidden_activation = nn::Activation::tanh;
  nn::TrainerConfig trainer = {nn::TrainerKind::adam, 0.01};  // the same default as Fido

  double learning_rate = 0.95;  // α in Eq. 3, in (0, 1]
  double discount = 0.2;        // γ in Eq. 3, in [0, 1)
  std::size_t network_steps = 2;  // trainer steps per update

  Exploration exploration = Exploration::boltzmann;
  double temperature = 0.15;  // Boltzmann temperature (the paper's constant)
  double epsilon = 0.1;       // ε-greedy: probability of a uniform random action

  bool experience_replay = true;
  std::size_t replay_capacity = 256;
  std::size_t replays_per_reward = 16;  // uniformly sampled past experiences per reward

  void validate() const;
  std::size_t action_dims() const { return actions.empty() ? 0 : actions.front().size(); }
};

// A grid of `levels` evenly spaced values per dimension over a box: levels^dims actions.
std::vector<std::vector<double>> action_grid(std::span<const double> action_min,
                                             std::span<const double> action_max,
                                             std::size_t levels);

class DiscreteQLearner final : public Learner {
 public:
  explicit DiscreteQLearner(DiscreteQLearnerConfig config);
  ~DiscreteQLearner() override;
  DiscreteQLearner(const DiscreteQLearner& other);
  DiscreteQLearner& operator=(const DiscreteQLearner& other);
  DiscreteQLearner(DiscreteQLearner&& other) noexcept;
  DiscreteQLearner& operator=(DiscreteQLearner&& other) noexcept;

  using Learner::best_action;
  using Learner::choose_action;
  using Learner::reward;
  std::vector<double> choose_action(std::span<const double> state) override;
  std::vector<double> best_action(std::span<const double> state) const override;
  void reward(double reward, std::span<const double> new_state) override;
  void reset() override;
  LearnerStats stats() const override;

  const DiscreteQLearnerConfig& config() const;

  // The same model format and guarantees as ControlSystem.
#if !defined(FIDO_NO_FILESYSTEM)  // CMake option FIDO_WITH_FILESYSTEM (default ON)
  void save(const std::filesystem::path& file) const;
  static DiscreteQLearner load(const std::filesystem::path& file);
#endif
  std::vector<std::uint8_t> to_bytes() const;
  static DiscreteQLearner from_bytes(std::span<const std::uint8_t> bytes);

  struct Impl;

 private:
  explicit DiscreteQLearner(std::unique_ptr<Impl> impl);
  static DiscreteQLearner decode(std::span<const std::uint8_t> bytes, const std::string& source);
  std::unique_ptr<Impl> impl_;
};

}  // namespace fido
