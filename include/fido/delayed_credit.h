// Credit for rewards that come late (docs/live-training.md): a robot that acts without waiting
// records each transition with the time its action was taken; a person's reward, given some
// fraction of a second after what it rates, is applied to the transitions whose action was in force
// during a window before the reward, through a learner's learn(state, action, reward, next_state).
//
// The delay model is TAMER's (Knox & Stone 2009): the delay between an event and the person's
// reward is uniform over [window_min, window_max]. A transition whose action was taken at a and
// stayed in force until the next record's action time (the last one: until the reward) has the
// credit weight
//   w = |[a, a_next) ∩ [t - window_max, t - window_min]| / (window_max - window_min),
// the probability that the rated moment fell while it was in force; the weights of a window the
// records cover sum to 1. config.rule says how a weight enters the learning.
//
// Usage, in a loop at the control rate:
//   fido::DelayedCredit credit;                    // window 0.2-1.0 s
//   auto action = learner.choose_action(state);    // at time t0
//   ... act, wait for the next tick, read next_state ...
//   credit.record(t0, state, action, next_state);
//   if (person_rewarded) credit.reward(now, r, learner);
//
// Times are seconds on any monotone clock the caller picks; the class never reads a clock. Not
// thread-safe.
#pragma once

#include <cstddef>
#include <functional>
#include <span>
#include <string_view>
#include <vector>

#include "fido/control_system.h"
#include "fido/kernel_q_learner.h"

namespace fido {

// How a transition's weight w enters its learn() call. Measured with `fido bench --person live`
// (docs/live-training.md, "The credit rule").
enum class CreditRule {
  full,         // every transition with w > 0 learns the whole reward r
  relative,     // each learns r * w / max(w): the inner ones r, the window's edges less
  scaled,       // each learns r * w (TAMER's credit; the weights of a covered window sum to 1)
  most_likely,  // only the transition of largest w learns r (ties: nearest the window's centre)
  // Model-based (an EM-style assignment of one reward to the unknown rated transition): each
  // transition's responsibility is rho ∝ w * N(r; m, sd^2 + reward_noise^2), m and sd being what
  // the learner's own model expects of its immediate reward (KernelQLearner: from predict(); see
  // expected_reward). As the model learns, the credit sharpens on the transition that explains r.
  // Without a model (ControlSystem, a LearnFunction alone) rho = w.
  responsible,     // only the transition of largest rho learns r (ties: nearest the centre)
  responsibility,  // each learns r * rho / max(rho)
  // The reward as what it is, a rating of one unknown transition of the window (a mixture
  // likelihood, fitted by EM inside the learner): KernelQLearner::learn_credited() with the window
  // as one group, each member weighted by w. The members' responsibilities are re-estimated after
  // every reward under the model fitted to everything else. Of a window with more than
  // kKernelMaxCreditGroup transitions, those of largest w (ties: nearest the centre) form the group.
  // Without a learner that takes groups (ControlSystem, a LearnFunction alone) it is `relative`.
  mixture,
};

// The kernel learner's memory for live training under the rule mixture: at 10 Hz a reward adds
// about 9 points, so 128 points (the default) hold only the last ~14 rewards. With 384 the live
// line robot follows the line on 15 of 16 seeds against 5 with 128 (docs/live-training.md,
// "Memory").
inline constexpr std::size_t kLiveMixtureMemory = 384;

// `config` for live training under credit rule `rule`: for the rule mixture, a memory of at least
// kLiveMixtureMemory points; for the others, `config` as it is (with `scaled`, 384 points did no
// better on the live bench than 128). Its other fields are left alone, so an ablated config stays
// ablated (live_training_config(config) sets the local scale's grid, the default's already).
KernelQLearnerConfig live_training_config(KernelQLearnerConfig config, CreditRule rule);

// The rule when none is asked for, by measurement (docs/live-training.md, "The credit rule"):
// scaled for the kernel learner (KernelQLearner), relative for any other learner.
CreditRule default_credit_rule(const Learner& learner);
inline constexpr CreditRule kKernelDefaultCreditRule = CreditRule::scaled;
inline constexpr CreditRule kOtherDefaultCreditRule = CreditRule::relative;

// Every rule, in the order above.
std::span<const CreditRule> all_credit_rules();
// "full", "relative", "scaled", "most_likely", "responsible", "responsibility", "mixture".
std::string_view credit_rule_name(CreditRule rule);
// The rule named `name` (as credit_rule_name writes it). Throws std::invalid_argument otherwise.
CreditRule parse_credit_rule(std::string_view name);

struct DelayedCreditConfig {
  double window_min = 0.2;     // seconds: the shortest delay between an action and the reward for it
  double window_max = 1.0;     // seconds: the longest; window_min < window_max, both >= 0 and finite
  std::size_t capacity = 512;  // transitions kept at most; the oldest leaves first. In [1, 1e6]
  // relative: the measured choice for Fido's ControlSystem; default_credit_rule() gives each
  // learner's (docs/live-training.md).
  CreditRule rule = CreditRule::relative;
  // The rules responsible, responsibility and mixture: the standard deviation of the person's
  // reward around what the model expects, added to the model's own; finite and > 0.
  double reward_noise = 0.2;
  // Throws std::invalid_argument naming the first bad field and its value.
  void validate() const;
};

// What a learner's model expects of a transition's immediate reward.
struct RewardExpectation {
  double mean = 0.0, sd = 0.0;  // sd >= 0
};

// The kernel learner's expectation of the immediate reward of (state, action, next_state): it
// learns Q(s, a) = r + discount * max_a' Q(s', a'), so m = mean Q(s, a) - discount * mean Q(s',
// best_action(s')), and sd is Q(s, a)'s posterior sd. Throws std::invalid_argument as predict().
RewardExpectation expected_reward(const KernelQLearner& learner, std::span<const double> state,
                                  std::span<const double> action,
                                  std::span<const double> next_state);

class DelayedCredit {
 public:
  using LearnFunction =
      std::function<void(std::span<const double> state, std::span<const double> action,
                         double reward, std::span<const double> next_state)>;
  using ExpectFunction = std::function<RewardExpectation(
      std::span<const double> state, std::span<const double> action,
      std::span<const double> next_state)>;

  // Throws std::invalid_argument when the config is invalid.
  explicit DelayedCredit(DelayedCreditConfig config = {});

  // Records that at `time` (seconds on any monotone clock, non-decreasing) the robot in `state`
  // took `action` and then read `next_state`. Time going backwards (before the last record's; a
  // record may come after a reward with an earlier time, since next_state is read one tick later),
  // NaN/inf in any argument, an empty state or action, or sizes that differ from the first
  // record's (since construction or clear()) throw std::invalid_argument and change nothing.
  // Record each transition as soon as its next_state is read: a reward reaches only what was
  // recorded before it.
  void record(double time, std::span<const double> state, std::span<const double> action,
              std::span<const double> next_state);

  // Credits `reward` (finite, |r| <= kMaxRewardMagnitude), given at `time` (>= the last record's
  // and the last reward's time), to the recorded transitions whose action was in force during
  // [time - window_max, time - window_min] (weight > 0; for every one of them but the window's
  // oldest, the action time lies in that window), through `learn`, oldest first, by config().rule.
  // Returns how many it reached (0: none in the window, nothing learned). Bad input throws
  // std::invalid_argument and changes nothing. An exception from `learn` propagates; the
  // transitions it had already reached have learned, and nothing else changed (the reward's time
  // is not taken as the last, last_credited_times() stays).
  std::size_t reward(double time, double reward, const LearnFunction& learn);
  // The same, with a model for the rules responsible and responsibility: `expect` is asked about
  // every transition in the window before any learns (an exception from it changes nothing). An
  // empty `expect`: no model. The other rules ignore it.
  std::size_t reward(double time, double reward, const LearnFunction& learn,
                     const ExpectFunction& expect);
  std::size_t reward(double time, double reward, ControlSystem& learner);  // learner.learn(...)
  // learner.learn(...); its model is expected_reward(learner, ...); rule mixture:
  // learner.learn_credited(...).
  std::size_t reward(double time, double reward, KernelQLearner& learner);
  // One of the two above, by the learner's type; another learner throws std::invalid_argument
  // (it has no learn()) and changes nothing.
  std::size_t reward(double time, double reward, Learner& learner);

  // The action times of the transitions the last reward() reached, oldest first (for the page's
  // timeline); with rule most_likely, the one that learned. Empty before the first reward.
  const std::vector<double>& last_credited_times() const;
  // The credit weights of the same transitions (w above, before the rule applies it; for the
  // rules responsible and responsibility, the responsibilities rho, which sum to 1).
  const std::vector<double>& last_credited_weights() const;

  std::size_t size() const;
  // Forgets every transition, the last reward and the recorded sizes; keeps the config.
  void clear();
  const DelayedCreditConfig& config() const;

 private:
  std::size_t slot_of(std::size_t k) const;  // the k-th oldest transition's slot
  std::size_t stride() const { return 2 * state_dims_ + action_dims_; }
  void check_reward(double time, double reward) const;
  // Fills scratch_slots_ and scratch_weights_ with the transitions of positive weight for a
  // reward at `time`, oldest first.
  void weigh(double time);
  // reward() with, for rule mixture, a learner that takes groups (nullptr: none).
  std::size_t credit(double time, double reward, const LearnFunction& learn, const ExpectFunction& expect,
                     KernelQLearner* grouped);
  // Rule mixture: the group for learn_credited() from the weighed window (at most
  // kKernelMaxCreditGroup), into scratch_group_; fills `times` and `weights` as reward() reports.
  void group_window(double time, std::vector<double>& times, std::vector<double>& weights);

  DelayedCreditConfig config_;
  std::size_t state_dims_ = 0, action_dims_ = 0;  // 0 until the first record
  std::vector<double> times_;    // ring of action times, by slot
  std::vector<double> storage_;  // ring of (state, action, next_state), by slot
  std::size_t head_ = 0;         // slot of the oldest
  std::size_t count_ = 0;
  bool has_record_ = false, has_reward_ = false;
  double last_record_time_ = 0.0, last_reward_time_ = 0.0;
  std::vector<double> credited_times_, credited_weights_;
  std::vector<std::size_t> scratch_slots_;
  std::vector<double> scratch_weights_, scratch_times_, scratch_credited_weights_;
  std::vector<double> scratch_log_scores_;
  std::vector<std::size_t> scratch_order_;
  std::vector<CreditedTransition> scratch_group_;
};

}  // namespace fido
