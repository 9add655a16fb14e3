#include "fido/delayed_credit.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace fido {
namespace {

constexpr std::size_t kMaxCapacity = 1000000;

std::string number(double value) {
  std::string text = std::to_string(value);
  if (std::isnan(value)) text = "nan";
  return text;
}

void check_finite(std::span<const double> values, const char* what) {
  for (std::size_t i = 0; i < values.size(); ++i) {
    if (!std::isfinite(values[i])) {
      throw std::invalid_argument(std::string("DelayedCredit::record: ") + what + "[" +
                                  std::to_string(i) + "] is " + number(values[i]) +
                                  "; it must be finite");
    }
  }
}

}  // namespace

KernelQLearnerConfig live_training_config(KernelQLearnerConfig config, CreditRule rule) {
  if (rule == CreditRule::mixture) config.memory_capacity = std::max(config.memory_capacity, kLiveMixtureMemory);
  return config;
}

CreditRule default_credit_rule(const Learner& learner) {
  return dynamic_cast<const KernelQLearner*>(&learner) != nullptr ? kKernelDefaultCreditRule : kOtherDefaultCreditRule;
}

std::string_view credit_rule_name(CreditRule rule) {
  switch (rule) {
    case CreditRule::full: return "full";
    case CreditRule::relative: return "relative";
    case CreditRule::scaled: return "scaled";
    case CreditRule::most_likely: return "most_likely";
    case CreditRule::responsible: return "responsible";
    case CreditRule::responsibility: return "responsibility";
    case CreditRule::mixture: return "mixture";
  }
  throw std::invalid_argument("credit_rule_name: unknown CreditRule value");
}

std::span<const CreditRule> all_credit_rules() {
  static constexpr CreditRule kRules[] = {CreditRule::full,        CreditRule::relative,
                                          CreditRule::scaled,      CreditRule::most_likely,
                                          CreditRule::responsible, CreditRule::responsibility,
                                          CreditRule::mixture};
  return kRules;
}

CreditRule parse_credit_rule(std::string_view name) {
  std::string valid;
  for (CreditRule rule : all_credit_rules()) {
    if (credit_rule_name(rule) == name) return rule;
    valid += (valid.empty() ? "" : ", ") + std::string(credit_rule_name(rule));
  }
  throw std::invalid_argument("unknown credit rule '" + std::string(name) + "'; valid: " + valid);
}

void DelayedCreditConfig::validate() const {
  if (!std::isfinite(window_min) || window_min < 0.0) {
    throw std::invalid_argument("DelayedCreditConfig: window_min must be finite and >= 0, got " +
                                number(window_min));
  }
  if (!std::isfinite(window_max) || window_max <= window_min) {
    throw std::invalid_argument("DelayedCreditConfig: window_max must be finite and > window_min (" +
                                number(window_min) + "), got " + number(window_max));
  }
  if (capacity < 1 || capacity > kMaxCapacity) {
    throw std::invalid_argument("DelayedCreditConfig: capacity must be in [1, 1000000], got " +
                                std::to_string(capacity));
  }
  if (!std::isfinite(reward_noise) || reward_noise <= 0.0) {
    throw std::invalid_argument("DelayedCreditConfig: reward_noise must be finite and > 0, got " +
                                number(reward_noise));
  }
  (void)credit_rule_name(rule);  // throws for a value outside the enum
}

RewardExpectation expected_reward(const KernelQLearner& learner, std::span<const double> state,
                                  std::span<const double> action,
                                  std::span<const double> next_state) {
  const KernelQLearner::QPrediction q = learner.predict(state, action);
  const std::vector<double> best = learner.best_action(next_state);
  const double next_value = learner.predict(next_state, best).mean;
  return {q.mean - learner.config().discount * next_value, q.sd};
}

DelayedCredit::DelayedCredit(DelayedCreditConfig config) : config_(std::move(config)) {
  config_.validate();
}

std::size_t DelayedCredit::slot_of(std::size_t k) const {
  return (head_ + k) % config_.capacity;
}

void DelayedCredit::record(double time, std::span<const double> state,
                           std::span<const double> action, std::span<const double> next_state) {
  if (!std::isfinite(time)) {
    throw std::invalid_argument("DelayedCredit::record: time is " + number(time) +
                                "; it must be finite");
  }
  if (has_record_ && time < last_record_time_) {
    throw std::invalid_argument("DelayedCredit::record: time " + number(time) +
                                " is before the last record's, " + number(last_record_time_));
  }
  if (state.empty() || action.empty()) {
    throw std::invalid_argument("DelayedCredit::record: state and action must not be empty");
  }
  if (next_state.size() != state.size()) {
    throw std::invalid_argument("DelayedCredit::record: next_state has " +
                                std::to_string(next_state.size()) + " values, state " +
                                std::to_string(state.size()));
  }
  if (state_dims_ != 0 && (state.size() != state_dims_ || action.size() != action_dims_)) {
    throw std::invalid_argument(
        "DelayedCredit::record: sizes " + std::to_string(state.size()) + " (state) and " +
        std::to_string(action.size()) + " (action) differ from the first record's, " +
        std::to_string(state_dims_) + " and " + std::to_string(action_dims_));
  }
  check_finite(state, "state");
  check_finite(action, "action");
  check_finite(next_state, "next_state");

  state_dims_ = state.size();
  action_dims_ = action.size();
  std::size_t slot;
  if (count_ < config_.capacity) {
    slot = slot_of(count_);
    ++count_;
  } else {
    slot = head_;
    head_ = (head_ + 1) % config_.capacity;
  }
  if (slot == times_.size()) {  // the ring grows until it is full
    times_.push_back(0.0);
    storage_.resize(storage_.size() + stride());
  }
  times_[slot] = time;
  double* out = storage_.data() + slot * stride();
  out = std::copy(state.begin(), state.end(), out);
  out = std::copy(action.begin(), action.end(), out);
  std::copy(next_state.begin(), next_state.end(), out);
  has_record_ = true;
  last_record_time_ = time;
}

void DelayedCredit::check_reward(double time, double reward) const {
  if (!std::isfinite(time)) {
    throw std::invalid_argument("DelayedCredit::reward: time is " + number(time) +
                                "; it must be finite");
  }
  if (has_record_ && time < last_record_time_) {
    throw std::invalid_argument("DelayedCredit::reward: time " + number(time) +
                                " is before the last record's, " + number(last_record_time_));
  }
  if (has_reward_ && time < last_reward_time_) {
    throw std::invalid_argument("DelayedCredit::reward: time " + number(time) +
                                " is before the last reward's, " + number(last_reward_time_));
  }
  if (!std::isfinite(reward) || std::abs(reward) > kMaxRewardMagnitude) {
    throw std::invalid_argument("DelayedCredit::reward: reward is " + number(reward) +
                                "; it must be finite with magnitude <= 1e6");
  }
}

// TAMER's credit with a uniform delay density: the share of the window during which the
// transition's action was in force (its action time until the next one's; the newest: until the
// reward).
void DelayedCredit::weigh(double time) {
  scratch_slots_.clear();
  scratch_weights_.clear();
  const double lo = time - config_.window_max;
  const double hi = time - config_.window_min;
  const double length = config_.window_max - config_.window_min;
  for (std::size_t k = 0; k < count_; ++k) {
    const std::size_t slot = slot_of(k);
    const double start = times_[slot];
    if (start >= hi) break;  // this one and every newer one act after the window
    const double end = k + 1 < count_ ? times_[slot_of(k + 1)] : time;
    const double overlap = std::min(end, hi) - std::max(start, lo);
    if (overlap > 0.0) {
      scratch_slots_.push_back(slot);
      scratch_weights_.push_back(std::min(1.0, overlap / length));
    }
  }
}

std::size_t DelayedCredit::reward(double time, double reward, const LearnFunction& learn) {
  return this->reward(time, reward, learn, ExpectFunction());
}

std::size_t DelayedCredit::reward(double time, double reward, const LearnFunction& learn,
                                  const ExpectFunction& expect) {
  return credit(time, reward, learn, expect, nullptr);
}

void DelayedCredit::group_window(double time, std::vector<double>& times, std::vector<double>& weights) {
  const std::size_t n = scratch_slots_.size();
  std::vector<std::size_t>& order = scratch_order_;
  order.resize(n);
  for (std::size_t i = 0; i < n; ++i) order[i] = i;
  if (n > kKernelMaxCreditGroup) {
    // Keep the transitions of largest weight, ties to those nearest the window's centre, then put
    // them back in time order.
    const double centre = time - 0.5 * (config_.window_min + config_.window_max);
    const auto distance = [&](std::size_t i) { return std::abs(times_[scratch_slots_[i]] - centre); };
    std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
      if (scratch_weights_[a] != scratch_weights_[b]) return scratch_weights_[a] > scratch_weights_[b];
      return distance(a) < distance(b);
    });
    order.resize(kKernelMaxCreditGroup);
    std::sort(order.begin(), order.end());
  }
  scratch_group_.clear();
  for (std::size_t i : order) {
    const double* at = storage_.data() + scratch_slots_[i] * stride();
    scratch_group_.push_back({std::span<const double>(at, state_dims_),
                              std::span<const double>(at + state_dims_, action_dims_),
                              std::span<const double>(at + state_dims_ + action_dims_, state_dims_),
                              scratch_weights_[i]});
    times.push_back(times_[scratch_slots_[i]]);
    weights.push_back(scratch_weights_[i]);
  }
}

std::size_t DelayedCredit::credit(double time, double reward, const LearnFunction& learn,
                                  const ExpectFunction& expect, KernelQLearner* grouped) {
  check_reward(time, reward);
  if (!learn && grouped == nullptr) throw std::invalid_argument("DelayedCredit::reward: learn is empty");
  weigh(time);

  const std::size_t n = scratch_slots_.size();
  const auto part = [&](std::size_t slot, std::size_t offset, std::size_t size) {
    return std::span<const double>(storage_.data() + slot * stride() + offset, size);
  };
  const auto learn_slot = [&](std::size_t slot, double value) {
    learn(part(slot, 0, state_dims_), part(slot, state_dims_, action_dims_), value,
          part(slot, state_dims_ + action_dims_, state_dims_));
  };
  const bool model_rule =
      config_.rule == CreditRule::responsible || config_.rule == CreditRule::responsibility;
  // The weights the rule uses: w, or for the model rules the responsibilities rho.
  std::vector<double>& score = scratch_weights_;
  if (n > 0 && model_rule) {
    // rho_j ∝ w_j * N(r; m_j, sd_j^2 + noise^2), in logs against underflow; every expectation is
    // asked for before anything learns, so that one that throws changes nothing.
    std::vector<double>& log_score = scratch_log_scores_;
    log_score.assign(n, 0.0);
    const double noise2 = config_.reward_noise * config_.reward_noise;
    for (std::size_t i = 0; i < n; ++i) {
      log_score[i] = std::log(score[i]);
      if (!expect) continue;
      const std::size_t slot = scratch_slots_[i];
      const RewardExpectation e =
          expect(part(slot, 0, state_dims_), part(slot, state_dims_, action_dims_),
                 part(slot, state_dims_ + action_dims_, state_dims_));
      if (!std::isfinite(e.mean) || !std::isfinite(e.sd) || e.sd < 0.0) {
        throw std::invalid_argument("DelayedCredit::reward: the model's expectation is not finite");
      }
      const double variance = e.sd * e.sd + noise2;
      const double z = reward - e.mean;
      log_score[i] += -0.5 * std::log(variance) - 0.5 * z * z / variance;
    }
    const double top = *std::max_element(log_score.begin(), log_score.end());
    double sum = 0.0;
    for (std::size_t i = 0; i < n; ++i) sum += (score[i] = std::exp(log_score[i] - top));
    for (std::size_t i = 0; i < n; ++i) score[i] /= sum;
  }
  std::vector<double>& times = scratch_times_;
  std::vector<double>& weights = scratch_credited_weights_;
  times.clear();
  weights.clear();
  if (n == 0) {
    // nothing in the window
  } else if (config_.rule == CreditRule::mixture && grouped != nullptr) {
    group_window(time, times, weights);
    grouped->learn_credited(scratch_group_, reward, config_.reward_noise);
  } else if (config_.rule == CreditRule::most_likely || config_.rule == CreditRule::responsible) {
    const double centre = time - 0.5 * (config_.window_min + config_.window_max);
    const double largest = *std::max_element(score.begin(), score.end());
    std::size_t best = n;
    double best_distance = 0.0;
    for (std::size_t i = 0; i < n; ++i) {
      if (score[i] < largest * (1.0 - 1e-9)) continue;
      const std::size_t k_slot = scratch_slots_[i];
      // Distance from the window's centre to the part of the window this action covered.
      const double start = std::max(times_[k_slot], time - config_.window_max);
      const double end = std::min(i + 1 < n ? times_[scratch_slots_[i + 1]] : time,
                                  time - config_.window_min);
      const double distance = std::abs(0.5 * (start + end) - centre);
      if (best == n || distance < best_distance) {
        best = i;
        best_distance = distance;
      }
    }
    learn_slot(scratch_slots_[best], reward);
    times.push_back(times_[scratch_slots_[best]]);
    weights.push_back(score[best]);
  } else {
    const double largest = *std::max_element(score.begin(), score.end());
    for (std::size_t i = 0; i < n; ++i) {
      const double w = score[i];
      double value = reward;
      if (config_.rule == CreditRule::scaled) value = reward * w;
      if (config_.rule == CreditRule::relative || config_.rule == CreditRule::responsibility ||
          config_.rule == CreditRule::mixture) {
        value = reward * (w / largest);
      }
      learn_slot(scratch_slots_[i], value);
      times.push_back(times_[scratch_slots_[i]]);
      weights.push_back(w);
    }
  }
  // Only now, so that a learn() that throws at once (a learner of other sizes) changes nothing.
  has_reward_ = true;
  last_reward_time_ = time;
  credited_times_.swap(times);
  credited_weights_.swap(weights);
  return credited_times_.size();
}

std::size_t DelayedCredit::reward(double time, double reward, ControlSystem& learner) {
  return this->reward(time, reward,
                      [&learner](std::span<const double> s, std::span<const double> a, double r,
                                 std::span<const double> next) { learner.learn(s, a, r, next); });
}

std::size_t DelayedCredit::reward(double time, double reward, KernelQLearner& learner) {
  return credit(
      time, reward,
      [&learner](std::span<const double> s, std::span<const double> a, double r,
                 std::span<const double> next) { learner.learn(s, a, r, next); },
      [&learner](std::span<const double> s, std::span<const double> a,
                 std::span<const double> next) { return expected_reward(learner, s, a, next); },
      &learner);
}

std::size_t DelayedCredit::reward(double time, double reward, Learner& learner) {
  if (auto* kernel = dynamic_cast<KernelQLearner*>(&learner)) return this->reward(time, reward, *kernel);
  if (auto* fido = dynamic_cast<ControlSystem*>(&learner)) return this->reward(time, reward, *fido);
  throw std::invalid_argument(
      "DelayedCredit::reward: the learner has no learn(); use a ControlSystem or a KernelQLearner");
}

const std::vector<double>& DelayedCredit::last_credited_times() const { return credited_times_; }
const std::vector<double>& DelayedCredit::last_credited_weights() const {
  return credited_weights_;
}
std::size_t DelayedCredit::size() const { return count_; }
const DelayedCreditConfig& DelayedCredit::config() const { return config_; }

void DelayedCredit::clear() {
  state_dims_ = action_dims_ = 0;
  times_.clear();
  storage_.clear();
  head_ = count_ = 0;
  has_record_ = has_reward_ = false;
  last_record_time_ = last_reward_time_ = 0.0;
  credited_times_.clear();
  credited_weights_.clear();
}

}  // namespace fido
