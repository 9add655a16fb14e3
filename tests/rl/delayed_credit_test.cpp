#include "fido/delayed_credit.h"

#include "fido/discrete_q_learner.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <vector>

namespace fido {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

struct Call {
  std::vector<double> state, action;
  double reward;
  std::vector<double> next;
};

// A learn function that keeps every call.
struct Recorder {
  std::vector<Call> calls;
  DelayedCredit::LearnFunction function() {
    return [this](std::span<const double> s, std::span<const double> a, double r,
                  std::span<const double> n) {
      calls.push_back({{s.begin(), s.end()}, {a.begin(), a.end()}, r, {n.begin(), n.end()}});
    };
  }
};

// Records at 10 Hz from t = 0: state {k}, action {k / 10}, next state {k + 1}.
void record_ticks(DelayedCredit& credit, int ticks, double start = 0.0) {
  for (int k = 0; k < ticks; ++k) {
    const double s = k, a = k / 10.0, n = k + 1;
    credit.record(start + 0.1 * k, std::span(&s, 1), std::span(&a, 1), std::span(&n, 1));
  }
}

DelayedCreditConfig with_rule(CreditRule rule) {
  DelayedCreditConfig config;
  config.rule = rule;
  return config;
}

TEST(DelayedCredit, DefaultsAreTheIssuesWindow) {
  const DelayedCredit credit;
  EXPECT_EQ(credit.config().window_min, 0.2);
  EXPECT_EQ(credit.config().window_max, 1.0);
  EXPECT_EQ(credit.config().capacity, 512u);
  EXPECT_EQ(credit.config().rule, CreditRule::relative);
  EXPECT_EQ(credit.size(), 0u);
  EXPECT_TRUE(credit.last_credited_times().empty());
}

TEST(DelayedCredit, FullRuleReachesTheActionsInForceDuringTheWindow) {
  DelayedCredit credit(with_rule(CreditRule::full));
  record_ticks(credit, 21);  // actions at 0.0, 0.1, ..., 2.0
  Recorder recorder;
  // Window [1.05, 1.85]: the actions taken at 1.0 (in force until 1.1) through 1.8.
  EXPECT_EQ(credit.reward(2.05, 0.5, recorder.function()), 9u);
  ASSERT_EQ(recorder.calls.size(), 9u);
  for (std::size_t i = 0; i < 9; ++i) {
    const double k = 10.0 + static_cast<double>(i);
    EXPECT_EQ(recorder.calls[i].state, std::vector<double>{k});
    EXPECT_NEAR(recorder.calls[i].action[0], k / 10.0, 1e-12);
    EXPECT_EQ(recorder.calls[i].next, std::vector<double>{k + 1.0});
    EXPECT_EQ(recorder.calls[i].reward, 0.5);
  }
  const auto& times = credit.last_credited_times();
  ASSERT_EQ(times.size(), 9u);
  EXPECT_NEAR(times.front(), 1.0, 1e-12);
  EXPECT_NEAR(times.back(), 1.8, 1e-12);
}

TEST(DelayedCredit, WindowEdgesAreExact) {
  DelayedCredit credit;
  record_ticks(credit, 21);
  Recorder recorder;
  // Window [1.0, 1.8] exactly on action times: 1.0 .. 1.7 are in force inside it; the action at
  // 1.8 starts at the window's end and the one at 0.9 ends at its start, so neither is reached.
  EXPECT_EQ(credit.reward(2.0, 1.0, recorder.function()), 8u);
  EXPECT_NEAR(credit.last_credited_times().front(), 1.0, 1e-9);
  EXPECT_NEAR(credit.last_credited_times().back(), 1.7, 1e-9);
}

TEST(DelayedCredit, UniformWeightsCoverTheWindow) {
  DelayedCredit credit;
  record_ticks(credit, 21);
  Recorder recorder;
  credit.reward(2.05, 1.0, recorder.function());
  const auto& w = credit.last_credited_weights();
  ASSERT_EQ(w.size(), 9u);
  double sum = 0.0;
  for (double x : w) sum += x;
  EXPECT_NEAR(sum, 1.0, 1e-9);
  // The two edge actions each cover 0.05 s of the 0.8 s window, the inner ones 0.1 s.
  EXPECT_NEAR(w.front(), 0.0625, 1e-9);
  EXPECT_NEAR(w.back(), 0.0625, 1e-9);
  for (std::size_t i = 1; i + 1 < w.size(); ++i) EXPECT_NEAR(w[i], 0.125, 1e-9);
}

TEST(DelayedCredit, ScaledRuleGivesRewardTimesWeight) {
  DelayedCredit credit(with_rule(CreditRule::scaled));
  record_ticks(credit, 21);
  Recorder recorder;
  credit.reward(2.05, 0.8, recorder.function());
  ASSERT_EQ(recorder.calls.size(), 9u);
  EXPECT_NEAR(recorder.calls.front().reward, 0.8 * 0.0625, 1e-12);
  EXPECT_NEAR(recorder.calls[4].reward, 0.8 * 0.125, 1e-12);
}

TEST(DelayedCredit, RelativeRuleGivesTheInnerOnesTheWholeReward) {
  DelayedCredit credit(with_rule(CreditRule::relative));
  record_ticks(credit, 21);
  Recorder recorder;
  credit.reward(2.05, -0.8, recorder.function());
  ASSERT_EQ(recorder.calls.size(), 9u);
  EXPECT_NEAR(recorder.calls.front().reward, -0.4, 1e-12);
  EXPECT_NEAR(recorder.calls[4].reward, -0.8, 1e-12);
  EXPECT_NEAR(recorder.calls.back().reward, -0.4, 1e-12);
}

TEST(DelayedCredit, MostLikelyRuleTeachesOnlyTheCentralAction) {
  DelayedCredit credit(with_rule(CreditRule::most_likely));
  record_ticks(credit, 21);
  Recorder recorder;
  // Window [1.05, 1.85], centre 1.45: the action at 1.4 covers it.
  EXPECT_EQ(credit.reward(2.05, 1.0, recorder.function()), 1u);
  ASSERT_EQ(recorder.calls.size(), 1u);
  EXPECT_EQ(recorder.calls[0].state, std::vector<double>{14.0});
  EXPECT_EQ(recorder.calls[0].reward, 1.0);
  ASSERT_EQ(credit.last_credited_times().size(), 1u);
  EXPECT_NEAR(credit.last_credited_times()[0], 1.4, 1e-12);
}

// A model that expects reward `value` of the transition from state `who` and 0 of every other,
// with standard deviation `sd`.
DelayedCredit::ExpectFunction expects(double who, double value, double sd) {
  return [=](std::span<const double> s, std::span<const double>, std::span<const double>) {
    return RewardExpectation{s[0] == who ? value : 0.0, sd};
  };
}

TEST(DelayedCredit, ResponsibleRuleTeachesTheTransitionTheModelSaysExplainsTheReward) {
  DelayedCredit credit(with_rule(CreditRule::responsible));
  record_ticks(credit, 21);
  Recorder recorder;
  // Window [1.05, 1.85]: the model expects 1 only of state 11 (action at 1.1), far from the centre.
  EXPECT_EQ(credit.reward(2.05, 1.0, recorder.function(), expects(11.0, 1.0, 0.05)), 1u);
  ASSERT_EQ(recorder.calls.size(), 1u);
  EXPECT_EQ(recorder.calls[0].state, std::vector<double>{11.0});
  EXPECT_NEAR(credit.last_credited_times()[0], 1.1, 1e-12);
  EXPECT_GT(credit.last_credited_weights()[0], 0.9);  // its responsibility
  // A reward of 0 is explained by all the others alike: the centre's (1.4) learns it.
  EXPECT_EQ(credit.reward(2.05, 0.0, recorder.function(), expects(11.0, 1.0, 0.05)), 1u);
  EXPECT_EQ(recorder.calls.back().state, std::vector<double>{14.0});
  // No model: the delay weights alone, as most_likely.
  EXPECT_EQ(credit.reward(2.05, 1.0, recorder.function()), 1u);
  EXPECT_EQ(recorder.calls.back().state, std::vector<double>{14.0});
}

TEST(DelayedCredit, ResponsibilityRuleScalesByTheResponsibilities) {
  DelayedCredit credit(with_rule(CreditRule::responsibility));
  record_ticks(credit, 21);
  Recorder recorder;
  EXPECT_EQ(credit.reward(2.05, 1.0, recorder.function(), expects(11.0, 1.0, 0.05)), 9u);
  double sum = 0.0;
  for (double rho : credit.last_credited_weights()) sum += rho;
  EXPECT_NEAR(sum, 1.0, 1e-12);
  for (const Call& call : recorder.calls) {
    if (call.state[0] == 11.0) {
      EXPECT_NEAR(call.reward, 1.0, 1e-12);  // the most responsible learns the whole reward
    } else {
      EXPECT_LT(call.reward, 0.01);  // the model says they would have earned 0
    }
  }
  // A model that knows nothing (a huge sd) leaves the delay weights: as relative.
  Recorder flat;
  credit.reward(2.05, 1.0, flat.function(), expects(11.0, 1.0, 1e6));
  EXPECT_NEAR(flat.calls[1].reward, 1.0, 1e-9);
  EXPECT_NEAR(flat.calls.front().reward, 0.5, 1e-6);  // the edge covers half a step
}

TEST(DelayedCredit, AModelThatThrowsOrIsNotFiniteChangesNothing) {
  DelayedCredit credit(with_rule(CreditRule::responsible));
  record_ticks(credit, 21);
  Recorder recorder;
  const DelayedCredit::ExpectFunction throws = [](auto, auto, auto) -> RewardExpectation {
    throw std::invalid_argument("model");
  };
  EXPECT_THROW(credit.reward(2.05, 1.0, recorder.function(), throws), std::invalid_argument);
  EXPECT_THROW(credit.reward(2.05, 1.0, recorder.function(), expects(11.0, kNaN, 0.1)),
               std::invalid_argument);
  EXPECT_TRUE(recorder.calls.empty());
  EXPECT_TRUE(credit.last_credited_times().empty());
  DelayedCreditConfig bad;
  bad.reward_noise = 0.0;
  EXPECT_THROW(DelayedCredit{bad}, std::invalid_argument);
}

TEST(DelayedCredit, KernelLearnersExpectationIsQMinusTheDiscountedNextValue) {
  KernelQLearnerConfig config;
  config.state_dims = 1;
  config.action_min = {-1.0};
  config.action_max = {1.0};
  KernelQLearner learner(config);
  for (int k = 0; k < 6; ++k) learner.learn({0.5}, {0.5}, 0.8, {0.5});
  const std::vector<double> s{0.5}, a{0.5};
  const RewardExpectation e = expected_reward(learner, s, a, s);
  const auto q = learner.predict(s, a);
  const double next = learner.predict(s, learner.best_action(s)).mean;
  EXPECT_NEAR(e.mean, q.mean - config.discount * next, 1e-12);
  EXPECT_EQ(e.sd, q.sd);
}

TEST(DelayedCredit, NewestActionIsInForceUntilTheReward) {
  DelayedCredit credit;
  const double s = 1.0, a = 0.0;
  credit.record(0.0, std::span(&s, 1), std::span(&a, 1), std::span(&s, 1));
  Recorder recorder;
  EXPECT_EQ(credit.reward(5.0, 1.0, recorder.function()), 1u);  // in force over the whole window
  EXPECT_NEAR(credit.last_credited_weights()[0], 1.0, 1e-12);
}

TEST(DelayedCredit, NothingInTheWindowLearnsNothing) {
  DelayedCredit credit;
  Recorder recorder;
  EXPECT_EQ(credit.reward(0.0, 1.0, recorder.function()), 0u);  // nothing recorded
  record_ticks(credit, 2, 10.0);  // 10.0 and 10.1: both after the window [9.15, 9.95]
  EXPECT_EQ(credit.reward(10.15, 1.0, recorder.function()), 0u);
  EXPECT_TRUE(recorder.calls.empty());
  EXPECT_TRUE(credit.last_credited_times().empty());
  // The newest action stays in force until a reward, so a later one reaches both.
  EXPECT_EQ(credit.reward(10.5, 1.0, recorder.function()), 2u);
}

TEST(DelayedCredit, CapacityEvictsTheOldest) {
  DelayedCreditConfig config;
  config.capacity = 4;
  DelayedCredit credit(config);
  record_ticks(credit, 10);  // 0.0 .. 0.9; keeps 0.6 .. 0.9
  EXPECT_EQ(credit.size(), 4u);
  Recorder recorder;
  // Window [0.0, 0.8]: of those kept, 0.6 and 0.7 are in force inside it.
  EXPECT_EQ(credit.reward(1.0, 1.0, recorder.function()), 2u);
  EXPECT_EQ(recorder.calls[0].state, std::vector<double>{6.0});
  EXPECT_EQ(recorder.calls[1].state, std::vector<double>{7.0});
}

TEST(DelayedCredit, ClearForgetsTransitionsTimesAndSizes) {
  DelayedCredit credit;
  record_ticks(credit, 10);
  Recorder recorder;
  credit.reward(1.0, 1.0, recorder.function());
  credit.clear();
  EXPECT_EQ(credit.size(), 0u);
  EXPECT_TRUE(credit.last_credited_times().empty());
  const std::vector<double> s = {1.0, 2.0}, a = {0.0, 0.0, 0.0};
  EXPECT_NO_THROW(credit.record(0.0, s, a, s));  // earlier time and new sizes are fine now
  EXPECT_EQ(credit.size(), 1u);
}

TEST(DelayedCredit, RecordAfterARewardMayCarryAnEarlierTime) {
  DelayedCredit credit;
  record_ticks(credit, 10);  // up to 0.9
  Recorder recorder;
  credit.reward(0.95, 1.0, recorder.function());
  const double s = 0.0, a = 0.0;
  EXPECT_NO_THROW(credit.record(0.9, std::span(&s, 1), std::span(&a, 1), std::span(&s, 1)));
}

TEST(DelayedCreditConfig, BadWindowsAndCapacitiesThrowNamingTheField) {
  const auto message_of = [](DelayedCreditConfig config) -> std::string {
    try {
      DelayedCredit credit(config);
    } catch (const std::invalid_argument& e) {
      return e.what();
    }
    return "";
  };
  DelayedCreditConfig config;
  config.window_min = 1.0;
  config.window_max = 1.0;
  EXPECT_NE(message_of(config).find("window_max"), std::string::npos);
  config.window_min = 1.5;
  EXPECT_NE(message_of(config).find("window_max"), std::string::npos);
  config = {};
  config.window_min = -0.1;
  EXPECT_NE(message_of(config).find("window_min"), std::string::npos);
  config.window_min = kNaN;
  EXPECT_NE(message_of(config).find("window_min"), std::string::npos);
  config = {};
  config.window_max = kNaN;
  EXPECT_NE(message_of(config).find("window_max"), std::string::npos);
  config.window_max = kInf;
  EXPECT_NE(message_of(config).find("window_max"), std::string::npos);
  config = {};
  config.capacity = 0;
  EXPECT_NE(message_of(config).find("capacity"), std::string::npos);
  config = {};
  config.rule = static_cast<CreditRule>(42);
  EXPECT_NE(message_of(config).find("CreditRule"), std::string::npos);
  EXPECT_NO_THROW(DelayedCreditConfig{}.validate());
}

TEST(DelayedCredit, RuleNamesRoundTrip) {
  EXPECT_EQ(all_credit_rules().size(), 7u);
  for (CreditRule rule : all_credit_rules()) EXPECT_EQ(parse_credit_rule(credit_rule_name(rule)), rule);
  EXPECT_EQ(credit_rule_name(CreditRule::mixture), "mixture");
  EXPECT_THROW(parse_credit_rule("best"), std::invalid_argument);
}

// A credit with 10 ticks recorded (0.0 .. 0.9); every bad call below must leave it as it was:
// the same size, and a following reward at 1.05 reaching the same 9 transitions (0.0 .. 0.8).
class DelayedCreditBadInput : public ::testing::Test {
 protected:
  void SetUp() override { record_ticks(credit, 10); }
  void expect_unchanged() {
    EXPECT_EQ(credit.size(), 10u);
    Recorder recorder;
    EXPECT_EQ(credit.reward(1.05, 1.0, recorder.function()), 9u);
    ASSERT_EQ(recorder.calls.size(), 9u);
    EXPECT_EQ(recorder.calls.front().state, std::vector<double>{0.0});
    EXPECT_EQ(recorder.calls.back().state, std::vector<double>{8.0});
  }
  void record(double time, std::vector<double> s, std::vector<double> a, std::vector<double> n) {
    credit.record(time, s, a, n);
  }
  DelayedCredit credit;
};

TEST_F(DelayedCreditBadInput, RecordTimeGoingBackwardsThrows) {
  EXPECT_THROW(record(0.85, {1.0}, {0.0}, {1.0}), std::invalid_argument);
  expect_unchanged();
}

TEST_F(DelayedCreditBadInput, RecordNonFiniteTimeThrows) {
  EXPECT_THROW(record(kNaN, {1.0}, {0.0}, {1.0}), std::invalid_argument);
  EXPECT_THROW(record(kInf, {1.0}, {0.0}, {1.0}), std::invalid_argument);
  expect_unchanged();
}

TEST_F(DelayedCreditBadInput, RecordNaNInAnyVectorThrows) {
  EXPECT_THROW(record(1.0, {kNaN}, {0.0}, {1.0}), std::invalid_argument);
  EXPECT_THROW(record(1.0, {1.0}, {kNaN}, {1.0}), std::invalid_argument);
  EXPECT_THROW(record(1.0, {1.0}, {0.0}, {kNaN}), std::invalid_argument);
  EXPECT_THROW(record(1.0, {1.0}, {-kInf}, {1.0}), std::invalid_argument);
  expect_unchanged();
}

TEST_F(DelayedCreditBadInput, RecordWrongSizesThrow) {
  EXPECT_THROW(record(1.0, {1.0, 2.0}, {0.0}, {1.0, 2.0}), std::invalid_argument);
  EXPECT_THROW(record(1.0, {1.0}, {0.0, 0.0}, {1.0}), std::invalid_argument);
  EXPECT_THROW(record(1.0, {1.0}, {0.0}, {1.0, 2.0}), std::invalid_argument);
  EXPECT_THROW(record(1.0, {}, {0.0}, {}), std::invalid_argument);
  EXPECT_THROW(record(1.0, {1.0}, {}, {1.0}), std::invalid_argument);
  expect_unchanged();
}

TEST_F(DelayedCreditBadInput, RewardTimeBeforeTheLastRecordThrows) {
  Recorder recorder;
  EXPECT_THROW(credit.reward(0.85, 1.0, recorder.function()), std::invalid_argument);
  EXPECT_TRUE(recorder.calls.empty());
  expect_unchanged();
}

TEST_F(DelayedCreditBadInput, RewardTimeBeforeTheLastRewardThrows) {
  Recorder recorder;
  EXPECT_EQ(credit.reward(1.0, 1.0, recorder.function()), 8u);  // 0.0 .. 0.7 in [0.0, 0.8]
  recorder.calls.clear();
  EXPECT_THROW(credit.reward(0.95, 1.0, recorder.function()), std::invalid_argument);
  EXPECT_TRUE(recorder.calls.empty());
  EXPECT_EQ(credit.last_credited_times().size(), 8u);
  expect_unchanged();
}

TEST_F(DelayedCreditBadInput, RewardNonFiniteOrHugeThrows) {
  Recorder recorder;
  EXPECT_THROW(credit.reward(kNaN, 1.0, recorder.function()), std::invalid_argument);
  EXPECT_THROW(credit.reward(kInf, 1.0, recorder.function()), std::invalid_argument);
  EXPECT_THROW(credit.reward(1.0, kNaN, recorder.function()), std::invalid_argument);
  EXPECT_THROW(credit.reward(1.0, -kInf, recorder.function()), std::invalid_argument);
  EXPECT_THROW(credit.reward(1.0, 2e6, recorder.function()), std::invalid_argument);
  EXPECT_THROW(credit.reward(1.0, 1.0, DelayedCredit::LearnFunction{}), std::invalid_argument);
  EXPECT_TRUE(recorder.calls.empty());
  expect_unchanged();
}

TEST_F(DelayedCreditBadInput, ALearnerOfOtherSizesThrowsAndChangesNothing) {
  KernelQLearnerConfig config;
  config.state_dims = 2;  // the records have 1
  config.action_min = {0.0};
  config.action_max = {1.0};
  KernelQLearner learner(config);
  EXPECT_THROW(credit.reward(1.0, 1.0, learner), std::invalid_argument);
  EXPECT_EQ(learner.stats().rewards, 0u);
  expect_unchanged();
}

TEST(DelayedCredit, CreditsBothContinuousLearners) {
  KernelQLearnerConfig kernel_config;
  kernel_config.state_dims = 1;
  kernel_config.action_min = {0.0};
  kernel_config.action_max = {1.0};
  KernelQLearner kernel(kernel_config);
  ControlSystemConfig fido_config;
  fido_config.state_dims = 1;
  fido_config.action_min = {0.0};
  fido_config.action_max = {1.0};
  ControlSystem fido(fido_config);
  DelayedCredit credit;
  record_ticks(credit, 20);
  EXPECT_EQ(credit.reward(2.05, 1.0, kernel), 9u);
  EXPECT_EQ(kernel.stats().rewards, 9u);
  EXPECT_EQ(credit.reward(2.05, 1.0, fido), 9u);
  EXPECT_EQ(fido.stats().rewards, 9u);
  // Each learner's measured rule (docs/live-training.md).
  EXPECT_EQ(default_credit_rule(kernel), CreditRule::scaled);
  EXPECT_EQ(default_credit_rule(fido), CreditRule::relative);
}

KernelQLearnerConfig one_by_one() {
  KernelQLearnerConfig c;
  c.state_dims = 1;
  c.action_min = {0.0};
  c.action_max = {1.0};
  return c;
}

TEST(DelayedCredit, MixtureRuleGivesTheKernelLearnerTheWindowAsOneGroup) {
  // The same as learn_credited() with the window's transitions and their delay weights.
  DelayedCreditConfig config;
  config.rule = CreditRule::mixture;
  config.reward_noise = 0.3;
  DelayedCredit credit(config);
  record_ticks(credit, 20);
  KernelQLearner through_credit(one_by_one()), direct(one_by_one());
  ASSERT_EQ(credit.reward(2.05, 0.8, through_credit), 9u);
  const std::vector<double>& weights = credit.last_credited_weights();
  ASSERT_EQ(weights.size(), 9u);
  std::vector<std::vector<double>> s, a, n;
  for (int k = 10; k <= 18; ++k) {  // the window [1.05, 1.85]: actions 1.0 .. 1.8
    s.push_back({static_cast<double>(k)});
    a.push_back({k / 10.0});
    n.push_back({k + 1.0});
  }
  std::vector<CreditedTransition> group;
  for (std::size_t j = 0; j < 9; ++j) group.push_back({s[j], a[j], n[j], weights[j]});
  direct.learn_credited(group, 0.8, 0.3);
  EXPECT_EQ(through_credit.to_bytes(), direct.to_bytes());
  EXPECT_DOUBLE_EQ(credit.last_credited_times().front(), 1.0);
  // Through the Learner overload, the same.
  KernelQLearner as_learner(one_by_one());
  DelayedCredit again(config);
  record_ticks(again, 20);
  Learner& base = as_learner;
  ASSERT_EQ(again.reward(2.05, 0.8, base), 9u);
  EXPECT_EQ(as_learner.to_bytes(), direct.to_bytes());
}

TEST(DelayedCredit, LiveTrainingConfigGivesMixtureItsMemory) {
  KernelQLearnerConfig c = one_by_one();
  c.local_variance_scales = {1.0};  // an ablation stays
  EXPECT_EQ(live_training_config(c, CreditRule::mixture).memory_capacity, kLiveMixtureMemory);
  EXPECT_EQ(live_training_config(c, CreditRule::mixture).local_variance_scales, std::vector<double>{1.0});
  EXPECT_EQ(live_training_config(c, CreditRule::scaled).memory_capacity, c.memory_capacity);
  c.memory_capacity = 512;
  EXPECT_EQ(live_training_config(c, CreditRule::mixture).memory_capacity, 512u) << "never smaller";
}

TEST(DelayedCredit, MixtureRuleWithoutAGroupedLearnerIsRelative) {
  DelayedCreditConfig config;
  config.rule = CreditRule::mixture;
  DelayedCredit mixture(config);
  config.rule = CreditRule::relative;
  DelayedCredit relative(config);
  record_ticks(mixture, 20);
  record_ticks(relative, 20);
  Recorder a, b;
  mixture.reward(2.03, 0.5, a.function());
  relative.reward(2.03, 0.5, b.function());
  ASSERT_EQ(a.calls.size(), b.calls.size());
  for (std::size_t i = 0; i < a.calls.size(); ++i) EXPECT_EQ(a.calls[i].reward, b.calls[i].reward);
}

TEST(DelayedCredit, MixtureRuleKeepsTheLargestWeightsOfAWindowTooLargeForAGroup) {
  // At 100 Hz the window holds 80 transitions of equal weight: the group is the 64 nearest the
  // window's centre, in time order.
  DelayedCreditConfig config;
  config.rule = CreditRule::mixture;
  DelayedCredit credit(config);
  for (int k = 0; k < 200; ++k) {
    const double s = k, a = 0.5, n = k + 1;
    credit.record(0.01 * k, std::span(&s, 1), std::span(&a, 1), std::span(&n, 1));
  }
  KernelQLearner learner(one_by_one());
  const double t = 1.995;  // the window is [0.995, 1.795): actions 100..179, the edges' shares less
  ASSERT_EQ(credit.reward(t, 1.0, learner), kKernelMaxCreditGroup);
  EXPECT_EQ(learner.stats().rewards, kKernelMaxCreditGroup);
  const std::vector<double>& times = credit.last_credited_times();
  EXPECT_TRUE(std::is_sorted(times.begin(), times.end()));
  const double centre = t - 0.6;
  for (double at : times) EXPECT_LT(std::abs(at + 0.005 - centre), 0.34) << at;
}

TEST(DelayedCredit, LearnerOverloadRefusesALearnerWithoutLearn) {
  DiscreteQLearnerConfig c;
  c.state_dims = 1;
  c.actions = {{0.0}, {1.0}};
  DiscreteQLearner discrete(c);
  DelayedCredit credit;
  record_ticks(credit, 20);
  Learner& base = discrete;
  EXPECT_THROW(credit.reward(2.05, 1.0, base), std::invalid_argument);
  EXPECT_EQ(credit.size(), 20u);
  // Nothing was taken as the last reward: an earlier one is still accepted.
  Recorder r;
  EXPECT_EQ(credit.reward(2.05, 1.0, r.function()), 9u);
}

}  // namespace
}  // namespace fido
