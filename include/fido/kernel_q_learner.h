// A learner built for few rewards: kernel (Gaussian-process) Q-learning over the joint
// (state, action) input. It needs far fewer rewards than the paper's design on the benchmark
// (docs/benchmark.md) at the price of memory that grows with the points it keeps, so it is for
// robots with a Linux board (a Raspberry Pi Zero and up); fido::ControlSystem stays the learner for
// microcontrollers.
//
// Usage is the same as every fido::Learner:
//   fido::KernelQLearnerConfig config;
//   config.state_dims = 1;
//   config.action_min = {0.0};
//   config.action_max = {1.0};
//   fido::KernelQLearner learner(config);
//   auto action = learner.choose_action({light});
//   ... act ...
//   learner.reward(0.8, {light_after});
//
// The model (docs/algorithm.md, "Kernel Q-learning"): Q(s, a) is a Gaussian process with zero prior
// mean over x = (s, u), u being the action normalised to [-1, 1] per dimension, and the kernel
//   k(x, x') = (v lambda * exp(-|s - s'|^2 / (2 ls^2)) + w) * exp(-|u - u'|^2 / (2 la^2))  (local)
//            + c * (P + (P - 1 + rho) * u.u'),   P = (1 + s.s')^p                         (global)
// The local part fits any smooth response, and w the share of it that every state has in common;
// the global part lets a few samples of one state extend to every state (Q linear in the action
// with state-dependent slopes). Each stored transition (s, a, r, s') has the fitted-Q target
// r + discount * max over a' of mu(s', a'), refreshed round-robin as the model changes.
// Exploration is optimistic: the action maximising mu + exploration * sigma. The hyperparameters
// (ls, la, c, noise, p, w, lambda) are chosen from their grids
// by maximum a posteriori (marginal likelihood with a log-normal prior on ls), by hill climbing, as
// data arrive; while the memory holds at most 32 points, la stays where it is as long as a
// constant explains the targets as well as the model does (flat data say nothing about how fast
// the response varies). A change detector forgets the
// points from before the task changed.
//
// Every field other than state_dims, action_min, action_max and seed has one default that is the
// same for every task. Arithmetic is in double whatever FIDO_SCALAR is (the factor of a 128-point
// kernel matrix needs it). Not thread-safe. Copying clones the learner; moving is cheap.
#pragma once

#include <cstddef>
#include <cstdint>
#if !defined(FIDO_NO_FILESYSTEM)
#include <filesystem>
#endif
#include <initializer_list>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "fido/learner.h"

namespace fido {

// The most action dimensions KernelQLearner accepts: its action search keeps a grid of at least
// two levels per dimension.
inline constexpr std::size_t kKernelMaxActionDims = 12;

// The most transitions one KernelQLearner::learn_credited() call takes.
inline constexpr std::size_t kKernelMaxCreditGroup = 64;
// The most points memory_capacity (and action_length_hold_points) may name.
inline constexpr std::size_t kKernelMaxMemory = 1024;

// One transition of a late reward's credit window (KernelQLearner::learn_credited): what was done,
// and its prior probability of being the transition the reward rates (its delay weight, > 0; a
// group's weights are normalised to sum to 1).
struct CreditedTransition {
  std::span<const double> state, action, next_state;
  double weight = 1.0;
};

struct KernelQLearnerConfig {
  std::size_t state_dims = 0;
  std::vector<double> action_min, action_max;  // the box of allowed actions; min < max per dim
  std::uint64_t seed = 0;

  // The points (transitions) the model keeps, newest first; the oldest leaves when a new one
  // comes. In [2, 1024]. Cost grows as memory^2 per reward (docs/algorithm.md).
  std::size_t memory_capacity = 128;
  double discount = 0.7;               // γ of the fitted-Q targets, in [0, 1)
  std::size_t targets_per_reward = 8;  // stored targets refreshed per reward, round-robin

  // The hyperparameter grids searched by maximum a posteriori. Each is non-empty, positive
  // (linear_weights: >= 0) and finite; state_degrees in [1, 4].
  std::vector<double> state_length_scales = {0.1, 0.2, 0.35, 0.7, 1.4};  // ls
  std::vector<double> action_length_scales = {0.7, 1.4};                 // la (of u in [-1, 1])
  std::vector<double> linear_weights = {0.01, 0.1};                      // c
  std::vector<double> noise_variances = {0.01, 0.03, 0.1};               // of a target
  std::vector<std::size_t> state_degrees = {2};                          // p
  // w, >= 0: the weight of the action response that every state shares. Each sweep of the search
  // scores every value (it is the kernel's structure, not a scale).
  std::vector<double> shared_action_weights = {0.0, 0.1, 0.3, 1.0, 3.0};
  // The log-normal prior on ls: median and the standard deviation of ln ls. width 0: no prior.
  double state_length_prior = 0.7;
  double state_length_prior_width = 0.3;

  double local_variance = 1.0;      // v, >= 0 (0 switches the local part off)
  // The local part's prior variance is v * lambda, with lambda searched on this grid (positive; the
  // search starts at the value nearest 1) under a log-normal prior of median 1: the standard
  // deviation of ln lambda is local_variance_prior_width (0: no prior). A grid of {1} fixes it.
  // Searched by default (docs/algorithm.md, "Choices"): fewer rewards on stay-still, line and
  // noisy-line, and on the line robot of examples/robots/, at 1000 held-out seeds, the same share
  // of seeds that follow the line within the noise.
  std::vector<double> local_variance_scales = {0.1, 0.3, 1.0, 3.0};
  double local_variance_prior_width = 1.0;
  double pure_action_weight = 0.1;  // rho in [0, 1]: the weight of Q's state-independent slope

  // While the memory holds at most this many points, a sweep of the search leaves the action
  // length-scale where it is as long as a constant explains the targets as well as the model:
  // flat data say nothing about how fast the response varies over the action (docs/algorithm.md,
  // "Choices"). 0 switches the hold off; at most 1024.
  std::size_t action_length_hold_points = 32;

  std::size_t search_points = 32;  // action-grid points per search (>= 2^action_dims)
  double exploration = 1.5;        // the sigma weight (beta) of the optimistic action, >= 0

  // Forgetting: a CUSUM over the log-likelihood ratio of each new target under a model of the
  // last change_window points against the whole memory; above change_threshold, the points from
  // before the change are dropped. change_window 0 switches it off.
  std::size_t change_window = 4;
  double change_threshold = 3.0;

  // Throws std::invalid_argument naming the first bad field and its value.
  void validate() const;
  std::size_t action_dims() const { return action_min.size(); }
};

class KernelQLearner final : public Learner {
 public:
  // Throws std::invalid_argument when the config is invalid.
  explicit KernelQLearner(KernelQLearnerConfig config);
  ~KernelQLearner() override;
  KernelQLearner(const KernelQLearner& other);
  KernelQLearner& operator=(const KernelQLearner& other);
  KernelQLearner(KernelQLearner&& other) noexcept;
  KernelQLearner& operator=(KernelQLearner&& other) noexcept;

  using Learner::best_action;
  using Learner::choose_action;
  using Learner::reward;
  // The optimistic action for `state`. reward() prepares it for the state it is given, so the
  // usual loop's call costs a comparison.
  std::vector<double> choose_action(std::span<const double> state) override;
  // The action maximising the model's mean over the box (grid, then gradient steps).
  std::vector<double> best_action(std::span<const double> state) const override;
  void reward(double reward, std::span<const double> new_state) override;
  // Learns from an experience the caller observed: `action` (clamped into the box) taken in
  // `state` earned `reward` and led to `new_state`. The same learning as reward(); the pending
  // action is left as it was. Throws std::invalid_argument, changing nothing, for a wrong size or
  // a non-finite or too large value.
  void learn(std::span<const double> state, std::span<const double> action, double reward,
             std::span<const double> new_state);
  void learn(std::initializer_list<double> state, std::initializer_list<double> action,
             double reward, std::initializer_list<double> new_state) {
    learn(std::span<const double>(state.begin(), state.size()),
          std::span<const double>(action.begin(), action.size()), reward,
          std::span<const double>(new_state.begin(), new_state.size()));
  }
  // Learns a reward that rates one transition of `group` without saying which: a person's late
  // reward over its credit window (fido::DelayedCredit's rule `mixture`, docs/live-training.md).
  // Each member becomes a point of the memory that learns the whole reward and counts for rho of
  // an observation (its noise variance is divided by rho). rho starts at the member's normalised
  // weight; after the group, every group in the memory re-estimates its members' rho under the
  // model fitted to everything outside it (expectation-maximisation), so a reward's credit moves to
  // the member the rest of the data explain. reward_noise (finite, > 0) is the sd of the person's
  // reward around what the model expects. Members learn oldest first, each as learn() would, except
  // that the change detector does not see them. Costs one learn() per member, plus about n^3 / 6
  // multiply-adds for n points in memory and a factorisation when a responsibility moves (9
  // members at 384 points: 35 ms here, docs/live-training.md). Throws
  // std::invalid_argument, changing nothing, for an empty group, more than kKernelMaxCreditGroup
  // members, a member that learn() would refuse, a weight that is not finite and > 0, or a bad
  // reward or reward_noise.
  void learn_credited(std::span<const CreditedTransition> group, double reward, double reward_noise = 0.2);
  void reset() override;
  LearnerStats stats() const override;

  // The model's Q at (state, action): the posterior mean and standard deviation (the action is
  // clamped into the box). Changes nothing. Throws std::invalid_argument as learn() does.
  struct QPrediction {
    double mean = 0, sd = 0;
  };
  QPrediction predict(std::span<const double> state, std::span<const double> action) const;
  QPrediction predict(std::initializer_list<double> state, std::initializer_list<double> action) const {
    return predict(std::span<const double>(state.begin(), state.size()),
                   std::span<const double>(action.begin(), action.size()));
  }

  // The posterior standard deviation of Q at the last action chosen, as a share of its prior
  // standard deviation there: 1 knows nothing, 0 is certain. 1 before the first choice.
  double uncertainty() const;
  const KernelQLearnerConfig& config() const;

  // Persistence of the whole learner (memory, factor, targets, hyperparameters and their search,
  // change detector, RNG, pending and prepared actions). A loaded learner continues bit for bit as
  // the saved one would have. The same container and guarantees as ControlSystem's.
#if !defined(FIDO_NO_FILESYSTEM)  // CMake option FIDO_WITH_FILESYSTEM (default ON)
  void save(const std::filesystem::path& file) const;
  static KernelQLearner load(const std::filesystem::path& file);
#endif
  std::vector<std::uint8_t> to_bytes() const;
  static KernelQLearner from_bytes(std::span<const std::uint8_t> bytes);
  // The same, naming `source` in the errors.
  static KernelQLearner from_bytes(std::span<const std::uint8_t> bytes, const std::string& source);

  struct Impl;

 private:
  explicit KernelQLearner(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

// An upper bound, in bytes, on the heap a KernelQLearner built from `config` holds at any moment
// (at full memory, during a hyperparameter evaluation), with 32 bytes of allocator overhead per
// block. Throws std::invalid_argument when the config is invalid.
std::size_t memory_bound(const KernelQLearnerConfig& config);

// `config` for live training (fido::DelayedCredit, `fido serve --pace live`): the same, with the
// local scale lambda searched on {0.1, 0.3, 1, 3}. Under the live pace's credit a reward reaches the
// 8-9 transitions of its window, each with about an eighth of it (the kernel learner's `scaled`
// rule), so the size of the responses the learner sees is not the protocol's and has to come from
// the data. 100 runs of the seven live tasks (fido bench --person live): docs/live-training.md.
// The default config searches lambda on the same grid (at either pace, docs/algorithm.md), so this
// changes only a config that fixed it.
KernelQLearnerConfig live_training_config(KernelQLearnerConfig config);

}  // namespace fido
