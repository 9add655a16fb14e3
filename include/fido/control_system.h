// Fido's control system (paper §3): wire-fitted Q-learning with a neural network, driven by an
// uncertainty value that sets the exploration temperature, age-weighted experience replay, and an
// architecture search over hidden neurons and wires.
//
// Usage:
//   fido::ControlSystemConfig config;
//   config.state_dims = 1;
//   config.action_min = {0.0};
//   config.action_max = {1.0};
//   fido::ControlSystem fido(config);
//   auto action = fido.choose_action({light});
//   ... act ...
//   fido.reward(0.8, {light_after});
//
// Every field below has a default that works across tasks without tuning (universality is the
// claim); the bench shows what each switchable mechanism contributes. Internally actions are
// normalised to [-1, 1] per dimension, so the defaults do not depend on the units of the box.
//
// Not thread-safe. Copying clones the whole learner; moving is cheap (one pointer).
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

struct ControlSystemConfig {
  std::size_t state_dims = 0;
  std::vector<double> action_min, action_max;  // the box of allowed actions; min < max per dim
  std::uint64_t seed = 0;

  // --- Model (paper §3.1) -------------------------------------------------------------------
  std::vector<std::size_t> hidden_layers = {12};  // initial neurons per hidden layer
  nn::Activation hidden_activation = nn::Activation::tanh;
  std::size_t wires = 0;  // initial wire count; 0 picks 2 * action_dims + 2
  // Adam with step 0.01. The paper's Adadelta (trainer.kind = adadelta, learning_rate = 1) is one
  // switch away; measured on the toy tasks of tests/rl/learning_test.cpp it needs several times
  // more rewards, because its unit-free step starts near sqrt(epsilon). See docs/algorithm.md.
  nn::TrainerConfig trainer = {nn::TrainerKind::adam, 0.01};

  // --- Wire fitting and the Q update (Eq. 3, 4, 6) -------------------------------------------
  double smoothing = 0.01;        // c in Eq. 4
  double interpolation_k = 1e-4;  // k in Eq. 4
  double learning_rate = 1.0;     // α in Eq. 3, in (0, 1]; the wire step and trainer smooth instead
  double discount = 0.2;          // γ in Eq. 3, in [0, 1)
  std::size_t wire_steps = 8;     // gradient-descent steps on Eq. 6 per update
  double wire_step_size = 0.5;    // their step size for the wires' q-values
  double wire_action_step_size = 0.5;  // and for the wires' actions (normalised action units)
  std::size_t network_steps = 2;  // trainer steps fitting the network to the new wires

  // --- Exploration (§3.2, §3.3, Eq. 7) --------------------------------------------------------
  // Temperature = clamp(temperature_scale * uncertainty, temperature_floor, temperature_ceiling)
  // when adaptive; otherwise fixed_temperature (the paper's constant T ≈ 0.15).
  bool adaptive_temperature = true;
  double temperature_scale = 10.0;
  double temperature_floor = 0.08;  // keeps some exploration, so the robot can be retrained
  double temperature_ceiling = 1.0;
  double fixed_temperature = 0.15;
  // Boltzmann candidates: the wires' actions, plus uniform draws from the box, plus Gaussian
  // perturbations of the best wire. The cost is linear in action dimensions.
  std::size_t random_candidates = 8;
  std::size_t local_candidates = 4;
  double local_spread = 0.15;  // std. dev. of the perturbations, in normalised units

  // --- Experience replay (§3.4) ---------------------------------------------------------------
  bool experience_replay = true;
  std::size_t replay_capacity = 256;  // ring buffer; the oldest experience is overwritten
  double replay_half_life = 64.0;     // sampling weight halves every this many newer experiences
  // Replays per reward = clamp(replay_scale / uncertainty, replay_min, replay_max).
  double replay_scale = 0.01;
  std::size_t replay_min = 48;
  std::size_t replay_max = 96;

  // --- Dynamic architecture (§3.5, Eq. 8-10) --------------------------------------------------
  bool architecture_search = true;
  std::size_t architecture_interval = 100;  // rewards between SPSA steps
  std::size_t min_hidden = 4, max_hidden = 32;  // neurons per hidden layer
  std::size_t min_wires = 2, max_wires = 16;
  double spsa_gain = 4.0;           // a in Eq. 8 (a_n = a / (n + 1)^0.602; J is relative)
  double spsa_perturbation = 2.0;   // c in Eq. 9 (c_n = c / (n + 1)^0.101), in units
  std::size_t spsa_sample = 32;     // experiences for J (trained on one half, scored on the other)
  std::size_t spsa_epochs = 2;      // brief training passes before scoring

  // --- Fido additions (switchable; see docs/algorithm.md) -------------------------------------
  // Initialise the output biases so that the wires start spread over the action box (a Halton
  // sequence) with equal q, instead of all near the box centre.
  bool spread_initial_wires = true;

  // Throws std::invalid_argument naming the first bad field and its value. Besides the rules
  // given with each field, every count has a generous upper bound (e.g. 1000 network_steps,
  // kMaxDimensions state or action dimensions) so that no config can make a call run forever.
  void validate() const;
  std::size_t action_dims() const { return action_min.size(); }
  std::size_t initial_wires() const { return wires != 0 ? wires : 2 * action_dims() + 2; }
};

class ControlSystem final : public Learner {
 public:
  // Throws std::invalid_argument when the config is invalid.
  explicit ControlSystem(ControlSystemConfig config);
  ~ControlSystem() override;
  ControlSystem(const ControlSystem& other);
  ControlSystem& operator=(const ControlSystem& other);
  ControlSystem(ControlSystem&& other) noexcept;
  ControlSystem& operator=(ControlSystem&& other) noexcept;

  using Learner::best_action;
  using Learner::choose_action;
  using Learner::reward;
  std::vector<double> choose_action(std::span<const double> state) override;
  std::vector<double> best_action(std::span<const double> state) const override;
  void reward(double reward, std::span<const double> new_state) override;
  // Learns from an experience the caller observed instead of one choose_action() returned:
  // `action` (clamped into the box) taken in `state` earned `reward` and led to `new_state`. The
  // same learning as reward() (Eq. 3-6, replay, architecture steps; it counts as a reward in
  // stats()); the pending action, if any, is left as it was. For rewarding an action again (a
  // person pressing "good" twice) or learning from demonstrations. Throws std::invalid_argument,
  // changing nothing, for a wrong size or a non-finite or too large value.
  void learn(std::span<const double> state, std::span<const double> action, double reward,
             std::span<const double> new_state);
  void reset() override;
  LearnerStats stats() const override;

  // One architecture step now (SPSA over neurons and wires, Eq. 8-9; pruning by Eq. 10), whatever
  // config().architecture_search says; true when the model's shape changed. With
  // architecture_search on, reward() takes this step itself every architecture_interval rewards,
  // which makes those calls several times slower. A program with a hard per-reward budget (a
  // microcontroller's control loop) switches architecture_search off and calls this when it has
  // time, e.g. between trials. Needs spsa_sample experiences in the replay memory; does nothing
  // (false) before.
  bool adapt_architecture();

  // §3.2: mean squared difference between the wires before and after the last update.
  double uncertainty() const;
  // Eq. 7 temperature now in use.
  double temperature() const;
  const ControlSystemConfig& config() const;

  // Persistence of the whole learner: network and architecture, trainer state, replay memory,
  // uncertainty and temperature, RNG state, pending action and config. A loaded learner continues
  // exactly as the saved one would have. save() writes atomically (temp file + rename) and throws
  // ModelError on I/O failure; load() and from_bytes() throw ModelError for a missing, truncated,
  // corrupted, foreign or newer-version model, with a message naming the file ("<memory>" for
  // bytes) and the problem.
#if !defined(FIDO_NO_FILESYSTEM)  // CMake option FIDO_WITH_FILESYSTEM (default ON)
  void save(const std::filesystem::path& file) const;
  static ControlSystem load(const std::filesystem::path& file);
#endif
  std::vector<std::uint8_t> to_bytes() const;
  static ControlSystem from_bytes(std::span<const std::uint8_t> bytes);

  struct Impl;

 private:
  explicit ControlSystem(std::unique_ptr<Impl> impl);
  static ControlSystem decode(std::span<const std::uint8_t> bytes, const std::string& source);
  std::unique_ptr<Impl> impl_;
};

// An upper bound, in bytes, on the heap a ControlSystem built from `config` holds at any moment
// (including the architecture step's candidate model and the action a call returns), for sizing
// a microcontroller's heap. It counts every allocation at the largest shape the architecture
// search allows (max_hidden, max_wires; also with architecture_search off when the replay memory
// is on, since adapt_architecture() can still grow the model), plus 32 bytes of allocator
// overhead per block; it does
// not include the allocator's fragmentation. docs/small-hardware.md gives the formula and
// measured figures. Throws std::invalid_argument when the config is invalid.
std::size_t memory_bound(const ControlSystemConfig& config);

}  // namespace fido
