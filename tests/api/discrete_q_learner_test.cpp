// The public DiscreteQLearner API and action_grid(): calling conventions, the action set,
// argument and config validation, stats(), reset(), copy and move, and a small learning check.
#include "fido/discrete_q_learner.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <set>
#include <span>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "fido/learner.h"
#include "fido/rng.h"

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

using Actions = std::vector<std::vector<double>>;

fido::DiscreteQLearnerConfig make_config(std::size_t state_dims, Actions actions,
                                         std::uint64_t seed = 7) {
  fido::DiscreteQLearnerConfig c;
  c.state_dims = state_dims;
  c.actions = std::move(actions);
  c.seed = seed;
  return c;
}

// Two state values, nine two-dimensional actions.
fido::DiscreteQLearnerConfig small_config(std::uint64_t seed = 7) {
  const std::vector<double> lo = {-1.0, 0.0}, hi = {1.0, 10.0};
  return make_config(2, fido::action_grid(lo, hi, 3), seed);
}

std::vector<double> random_state(fido::Rng& rng, std::size_t dims) {
  std::vector<double> s(dims);
  for (double& v : s) v = rng.uniform(-1.0, 1.0);
  return s;
}

std::vector<std::uint64_t> bits(const std::vector<double>& values) {
  std::vector<std::uint64_t> out;
  for (double v : values) out.push_back(std::bit_cast<std::uint64_t>(v));
  return out;
}

struct Trace {
  std::vector<std::vector<std::uint64_t>> chosen, best;
};

Trace drive(fido::Learner& learner, std::size_t state_dims, std::uint64_t input_seed, int steps) {
  fido::Rng world(input_seed);
  Trace t;
  std::vector<double> state = random_state(world, state_dims);
  for (int i = 0; i < steps; ++i) {
    t.chosen.push_back(bits(learner.choose_action(state)));
    t.best.push_back(bits(learner.best_action(state)));
    const double r = world.uniform(-1.0, 1.0);
    state = random_state(world, state_dims);
    learner.reward(r, state);
  }
  return t;
}

void expect_same_trace(const Trace& a, const Trace& b) {
  ASSERT_EQ(a.chosen.size(), b.chosen.size());
  for (std::size_t i = 0; i < a.chosen.size(); ++i) {
    ASSERT_EQ(a.chosen[i], b.chosen[i]) << "choose_action differs at step " << i;
    ASSERT_EQ(a.best[i], b.best[i]) << "best_action differs at step " << i;
  }
}

// The index of `action` in `actions` (compared bit for bit), or -1.
long index_of(const std::vector<double>& action, const Actions& actions) {
  for (std::size_t i = 0; i < actions.size(); ++i) {
    if (bits(actions[i]) == bits(action)) return static_cast<long>(i);
  }
  return -1;
}

// ------------------------------------------------------------------------------------------------
// Calling conventions

TEST(DiscreteQLearnerCalls, VectorSpanAndBracedListGiveTheSameActions) {
  fido::DiscreteQLearner by_vector(small_config());
  fido::DiscreteQLearner by_list(small_config());
  fido::DiscreteQLearner by_span(small_config());
  const std::vector<double> s = {0.5, 0.2};
  const std::vector<double> next = {-0.1, 0.3};
  for (int i = 0; i < 10; ++i) {
    const std::vector<double> a = by_vector.choose_action(s);
    EXPECT_EQ(bits(a), bits(by_list.choose_action({0.5, 0.2})));
    EXPECT_EQ(bits(a), bits(by_span.choose_action(std::span<const double>(s))));
    EXPECT_EQ(bits(by_vector.best_action(s)), bits(by_list.best_action({0.5, 0.2})));
    by_vector.reward(0.25, next);
    by_list.reward(0.25, {-0.1, 0.3});
    by_span.reward(0.25, std::span<const double>(next));
  }
  EXPECT_EQ(by_list.stats().rewards, 10u);
  EXPECT_EQ(by_vector.to_bytes(), by_list.to_bytes());
  EXPECT_EQ(by_vector.to_bytes(), by_span.to_bytes());
}

TEST(DiscreteQLearnerCalls, WorkThroughLearnerReference) {
  fido::DiscreteQLearner direct(small_config());
  fido::DiscreteQLearner behind(small_config());
  fido::Learner& learner = behind;
  for (int i = 0; i < 10; ++i) {
    EXPECT_EQ(bits(learner.choose_action({0.5, 0.2})), bits(direct.choose_action({0.5, 0.2})));
    EXPECT_EQ(bits(learner.best_action({0.5, 0.2})), bits(direct.best_action({0.5, 0.2})));
    learner.reward(-0.5, {0.1, 0.1});
    direct.reward(-0.5, {0.1, 0.1});
  }
  EXPECT_EQ(learner.stats().rewards, 10u);
  EXPECT_EQ(learner.stats().actions, 9u);
  EXPECT_EQ(behind.to_bytes(), direct.to_bytes());
}

TEST(DiscreteQLearnerCalls, BestActionChangesNothing) {
  fido::DiscreteQLearner q(small_config());
  drive(q, 2, 3, 20);
  const auto before = q.to_bytes();
  const auto first = q.best_action({0.3, -0.3});
  for (int i = 0; i < 5; ++i) EXPECT_EQ(bits(q.best_action({0.3, -0.3})), bits(first));
  EXPECT_EQ(q.to_bytes(), before);
}

// ------------------------------------------------------------------------------------------------
// The action set

TEST(DiscreteQLearnerActions, OnlyActionsFromTheSet) {
  const Actions sets[] = {
      {{0.0}, {1.0}},
      {{-3.5}, {0.25}, {100.0}, {1e-300}},
      fido::action_grid(std::vector<double>{-1.0, 5.0, 0.0}, std::vector<double>{1.0, 6.0, 1e9}, 2),
      {{1.0, 2.0, 3.0, 4.0}, {-1.0, -2.0, -3.0, -4.0}, {0.0, 0.0, 0.0, 0.0}},
      {{42.0}},
  };
  for (const Actions& set : sets) {
    for (fido::Exploration e : {fido::Exploration::boltzmann, fido::Exploration::epsilon_greedy}) {
      fido::DiscreteQLearnerConfig c = make_config(3, set, 5);
      c.exploration = e;
      fido::DiscreteQLearner q(c);
      fido::Rng world(17);
      for (int i = 0; i < 150; ++i) {
        const std::vector<double> s = random_state(world, 3);
        ASSERT_GE(index_of(q.choose_action(s), set), 0) << "choose_action at step " << i;
        ASSERT_GE(index_of(q.best_action(s), set), 0) << "best_action at step " << i;
        const std::vector<double> far = {world.uniform(-1e3, 1e3), 0.0, 50.0};
        ASSERT_GE(index_of(q.best_action(far), set), 0) << "best_action(far) at step " << i;
        q.reward(world.uniform(-1.0, 1.0), random_state(world, 3));
      }
    }
  }
}

TEST(DiscreteQLearnerActions, PureEpsilonExplorationVisitsEveryAction) {
  fido::DiscreteQLearnerConfig c = small_config(3);
  c.exploration = fido::Exploration::epsilon_greedy;
  c.epsilon = 1.0;
  fido::DiscreteQLearner q(c);
  std::vector<int> seen(c.actions.size(), 0);
  for (int i = 0; i < 400; ++i) {
    const long k = index_of(q.choose_action({0.0, 0.0}), c.actions);
    ASSERT_GE(k, 0);
    ++seen[static_cast<std::size_t>(k)];
    q.reward(0.0, {0.0, 0.0});
  }
  for (std::size_t k = 0; k < seen.size(); ++k) EXPECT_GT(seen[k], 10) << "action " << k;
}

TEST(DiscreteQLearnerActions, GreedyExplorationPicksTheBestAction) {
  fido::DiscreteQLearnerConfig c = small_config(3);
  c.exploration = fido::Exploration::epsilon_greedy;
  c.epsilon = 0.0;
  fido::DiscreteQLearner q(c);
  fido::Rng world(2);
  for (int i = 0; i < 50; ++i) {
    const std::vector<double> s = random_state(world, 2);
    ASSERT_EQ(bits(q.choose_action(s)), bits(q.best_action(s))) << "step " << i;
    q.reward(world.uniform(-1, 1), random_state(world, 2));
  }
}

// A one-state bandit: action 6 pays 1, the others 0. Over many seeds the greedy policy finds it.
TEST(DiscreteQLearnerLearning, FindsTheBestArmOfABandit) {
  int found = 0;
  for (std::uint64_t seed = 1; seed <= 20; ++seed) {
    fido::DiscreteQLearnerConfig c = small_config(seed);
    c.discount = 0.0;
    fido::DiscreteQLearner q(c);
    for (int i = 0; i < 200; ++i) {
      const long k = index_of(q.choose_action({0.3, -0.2}), c.actions);
      q.reward(k == 6 ? 1.0 : 0.0, {0.3, -0.2});
    }
    if (index_of(q.best_action({0.3, -0.2}), c.actions) == 6) ++found;
  }
  EXPECT_GE(found, 19);
}

// ------------------------------------------------------------------------------------------------
// Bad calls throw std::invalid_argument and change nothing

class DiscreteQLearnerBadCall : public ::testing::Test {
 protected:
  void SetUp() override { drive(q_, 2, 11, 30); }
  template <class F>
  void expect_rejected(F call, const char* what) {
    const std::vector<std::uint8_t> before = q_.to_bytes();
    EXPECT_THROW(call(), std::invalid_argument) << what;
    EXPECT_EQ(q_.to_bytes(), before) << what << " changed the learner";
  }
  fido::DiscreteQLearner q_{small_config()};
};

TEST_F(DiscreteQLearnerBadCall, WrongStateDimension) {
  const std::vector<double> none, one = {0.1}, three = {0.1, 0.2, 0.3};
  expect_rejected([&] { q_.choose_action(none); }, "choose_action({})");
  expect_rejected([&] { q_.choose_action(one); }, "choose_action(1 value)");
  expect_rejected([&] { q_.choose_action({0.1, 0.2, 0.3}); }, "choose_action(3 values)");
  expect_rejected([&] { (void)q_.best_action(one); }, "best_action(1 value)");
  expect_rejected([&] { (void)q_.best_action(three); }, "best_action(3 values)");
  q_.choose_action({0.0, 0.0});
  expect_rejected([&] { q_.reward(0.5, one); }, "reward(new_state of 1 value)");
  expect_rejected([&] { q_.reward(0.5, three); }, "reward(new_state of 3 values)");
}

TEST_F(DiscreteQLearnerBadCall, NonFiniteState) {
  for (double bad : {kNaN, kInf, -kInf}) {
    for (std::size_t i = 0; i < 2; ++i) {
      std::vector<double> s = {0.1, 0.2};
      s[i] = bad;
      expect_rejected([&] { q_.choose_action(s); }, "choose_action(non-finite)");
      expect_rejected([&] { (void)q_.best_action(s); }, "best_action(non-finite)");
    }
  }
}

TEST_F(DiscreteQLearnerBadCall, NonFiniteRewardOrNewState) {
  q_.choose_action({0.4, 0.4});
  for (double bad : {kNaN, kInf, -kInf}) {
    expect_rejected([&] { q_.reward(bad, {0.0, 0.0}); }, "reward(non-finite reward)");
    expect_rejected([&] { q_.reward(0.5, {bad, 0.0}); }, "reward(non-finite new_state[0])");
    expect_rejected([&] { q_.reward(0.5, {0.0, bad}); }, "reward(non-finite new_state[1])");
  }
  fido::DiscreteQLearner twin(small_config());
  drive(twin, 2, 11, 30);
  twin.choose_action({0.4, 0.4});
  q_.reward(0.5, {0.0, 0.0});
  twin.reward(0.5, {0.0, 0.0});
  EXPECT_EQ(q_.to_bytes(), twin.to_bytes());
}

TEST_F(DiscreteQLearnerBadCall, RewardBeyondTheLimit) {
  q_.choose_action({0.4, 0.4});
  const double over = std::nextafter(fido::kMaxRewardMagnitude, kInf);
  expect_rejected([&] { q_.reward(over, {0.0, 0.0}); }, "reward just above the limit");
  expect_rejected([&] { q_.reward(-over, {0.0, 0.0}); }, "reward just below -limit");
  expect_rejected([&] { q_.reward(1e300, {0.0, 0.0}); }, "reward 1e300");
  EXPECT_NO_THROW(q_.reward(-fido::kMaxRewardMagnitude, {0.0, 0.0}));
}

// Rewards at the limit are legal, and must not overflow the model into NaN or infinity (which
// would also make to_bytes() write a model that from_bytes() refuses).
TEST(DiscreteQLearnerRewardLimit, RewardsAtTheLimitKeepTheModelFiniteAndLoadable) {
  fido::DiscreteQLearner l(small_config());
  for (int i = 0; i < 40; ++i) {
    l.choose_action({0.1 * (i % 7), 0.2});
    l.reward(i % 2 == 0 ? fido::kMaxRewardMagnitude : -fido::kMaxRewardMagnitude, {0.2, 0.1});
  }
  EXPECT_TRUE(std::isfinite(l.stats().uncertainty)) << l.stats().uncertainty;
  EXPECT_NO_THROW(fido::DiscreteQLearner::from_bytes(l.to_bytes()));
}

TEST_F(DiscreteQLearnerBadCall, RewardWithoutPendingAction) {
  expect_rejected(
      [&] {
        q_.reward(0.5, {0.0, 0.0});
      },
      "reward() after the pending one was consumed");
  q_.choose_action({0.0, 0.0});
  q_.reward(0.5, {0.0, 0.0});
  expect_rejected([&] { q_.reward(0.5, {0.0, 0.0}); }, "second reward()");
}

TEST(DiscreteQLearnerBadCallFresh, RewardBeforeAnyChooseAction) {
  fido::DiscreteQLearner q(small_config());
  const auto before = q.to_bytes();
  EXPECT_THROW(q.reward(0.5, {0.0, 0.0}), std::invalid_argument);
  EXPECT_EQ(q.to_bytes(), before);
  EXPECT_EQ(q.stats().rewards, 0u);
}

// ------------------------------------------------------------------------------------------------
// Config validation

void expect_bad_config(const fido::DiscreteQLearnerConfig& c, const std::string& field) {
  try {
    fido::DiscreteQLearner q(c);
    ADD_FAILURE() << field << ": no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find(field), std::string::npos)
        << "message \"" << e.what() << "\" does not name " << field;
  } catch (const std::exception& e) {
    ADD_FAILURE() << field << ": threw something other than std::invalid_argument: " << e.what();
  }
  EXPECT_THROW(c.validate(), std::invalid_argument) << field << ": validate() accepts it";
}

TEST(DiscreteQLearnerConfigValidation, DefaultsWithActionsAreValid) {
  EXPECT_NO_THROW(small_config().validate());
  EXPECT_NO_THROW(make_config(1, {{0.0}}).validate());  // a single action is a legal, dull set
}

TEST(DiscreteQLearnerConfigValidation, RejectsBadActionSets) {
  expect_bad_config(make_config(2, {}), "actions");
  expect_bad_config(make_config(2, Actions{std::vector<double>{}}), "actions[0]");
  expect_bad_config(make_config(2, Actions(2)), "actions[0]");
  expect_bad_config(make_config(2, {{0.0}, {1.0, 2.0}}), "actions[1]");
  expect_bad_config(make_config(2, {{0.0, 1.0}, {1.0, 2.0}, {3.0}}), "actions[2]");
  expect_bad_config(make_config(2, {{0.0}, {}}), "actions[1]");
  expect_bad_config(make_config(2, {{0.0}, {kNaN}}), "actions[1]");
  expect_bad_config(make_config(2, {{kInf}, {0.0}}), "actions[0]");
}

TEST(DiscreteQLearnerConfigValidation, RejectsBadFieldsAndNamesThem) {
  struct Case {
    const char* field;
    void (*edit)(fido::DiscreteQLearnerConfig&);
  };
  const Case cases[] = {
      {"state_dims", [](fido::DiscreteQLearnerConfig& c) { c.state_dims = 0; }},
      {"learning_rate", [](fido::DiscreteQLearnerConfig& c) { c.learning_rate = 0.0; }},
      {"learning_rate", [](fido::DiscreteQLearnerConfig& c) { c.learning_rate = kNaN; }},
      {"learning_rate", [](fido::DiscreteQLearnerConfig& c) { c.learning_rate = 1.01; }},
      {"discount", [](fido::DiscreteQLearnerConfig& c) { c.discount = 1.0; }},
      {"discount", [](fido::DiscreteQLearnerConfig& c) { c.discount = kNaN; }},
      {"discount", [](fido::DiscreteQLearnerConfig& c) { c.discount = -0.5; }},
      {"temperature", [](fido::DiscreteQLearnerConfig& c) { c.temperature = 0.0; }},
      {"temperature", [](fido::DiscreteQLearnerConfig& c) { c.temperature = kInf; }},
      {"epsilon", [](fido::DiscreteQLearnerConfig& c) { c.epsilon = 1.5; }},
      {"epsilon", [](fido::DiscreteQLearnerConfig& c) { c.epsilon = kNaN; }},
      {"replay_capacity", [](fido::DiscreteQLearnerConfig& c) { c.replay_capacity = 0; }},
      {"network_steps", [](fido::DiscreteQLearnerConfig& c) { c.network_steps = 0; }},
      {"hidden_layers",
       [](fido::DiscreteQLearnerConfig& c) {
         c.hidden_layers = {12, 0};
       }},
      {"exploration",
       [](fido::DiscreteQLearnerConfig& c) { c.exploration = static_cast<fido::Exploration>(9); }},
      {"hidden_activation",
       [](fido::DiscreteQLearnerConfig& c) {
         c.hidden_activation = static_cast<fido::nn::Activation>(200);
       }},
  };
  for (const Case& k : cases) {
    fido::DiscreteQLearnerConfig c = small_config();
    k.edit(c);
    expect_bad_config(c, k.field);
  }
}

// ------------------------------------------------------------------------------------------------
// action_grid()

TEST(ActionGrid, HasLevelsToTheDimsActions) {
  for (std::size_t dims = 1; dims <= 4; ++dims) {
    for (std::size_t levels = 2; levels <= 5; ++levels) {
      const std::vector<double> lo(dims, -1.0), hi(dims, 2.0);
      const Actions grid = fido::action_grid(lo, hi, levels);
      std::size_t expected = 1;
      for (std::size_t d = 0; d < dims; ++d) expected *= levels;
      ASSERT_EQ(grid.size(), expected) << dims << " dims, " << levels << " levels";
      std::set<std::vector<double>> unique(grid.begin(), grid.end());
      EXPECT_EQ(unique.size(), expected) << "duplicate actions";
      for (const auto& a : grid) ASSERT_EQ(a.size(), dims);
    }
  }
}

TEST(ActionGrid, ValuesAreEvenlySpacedFromMinToMax) {
  const Actions one = fido::action_grid(std::vector<double>{0.0}, std::vector<double>{1.0}, 5);
  EXPECT_EQ(one, (Actions{{0.0}, {0.25}, {0.5}, {0.75}, {1.0}}));

  const std::vector<double> lo = {-1.0, 10.0, 0.0}, hi = {1.0, 40.0, 1e-3};
  const Actions grid = fido::action_grid(lo, hi, 4);
  for (std::size_t d = 0; d < 3; ++d) {
    std::set<double> values;
    for (const auto& a : grid) values.insert(a[d]);
    ASSERT_EQ(values.size(), 4u) << "dim " << d;
    EXPECT_EQ(*values.begin(), lo[d]) << "dim " << d;
    EXPECT_DOUBLE_EQ(*values.rbegin(), hi[d]) << "dim " << d;
    const double step = (hi[d] - lo[d]) / 3.0;
    double expected = lo[d];
    for (double v : values) {
      EXPECT_NEAR(v, expected, 1e-12 * (hi[d] - lo[d])) << "dim " << d;
      expected += step;
    }
  }
  // Every combination appears: the grid is the Cartesian product.
  const Actions two =
      fido::action_grid(std::vector<double>{0.0, 5.0}, std::vector<double>{1.0, 6.0}, 2);
  const std::set<std::vector<double>> got(two.begin(), two.end());
  EXPECT_EQ(got, (std::set<std::vector<double>>{{0.0, 5.0}, {0.0, 6.0}, {1.0, 5.0}, {1.0, 6.0}}));
}

TEST(ActionGrid, RejectsBadArguments) {
  const std::vector<double> none, zero = {0.0}, one = {1.0}, two = {1.0, 1.0};
  const std::vector<double> nan = {kNaN}, inf = {kInf}, minus_inf = {-kInf};
  EXPECT_THROW(fido::action_grid(none, none, 3), std::invalid_argument);
  EXPECT_THROW(fido::action_grid(zero, two, 3), std::invalid_argument);
  EXPECT_THROW(fido::action_grid(two, zero, 3), std::invalid_argument);
  EXPECT_THROW(fido::action_grid(zero, one, 0), std::invalid_argument);
  EXPECT_THROW(fido::action_grid(zero, one, 1), std::invalid_argument);
  EXPECT_THROW(fido::action_grid(one, zero, 3), std::invalid_argument);
  EXPECT_THROW(fido::action_grid(one, one, 3), std::invalid_argument);
  EXPECT_THROW(fido::action_grid(nan, one, 3), std::invalid_argument);
  EXPECT_THROW(fido::action_grid(zero, nan, 3), std::invalid_argument);
  EXPECT_THROW(fido::action_grid(minus_inf, one, 3), std::invalid_argument);
  EXPECT_THROW(fido::action_grid(zero, inf, 3), std::invalid_argument);
}

TEST(ActionGrid, FeedsADiscreteQLearner) {
  const std::vector<double> lo = {-2.0, 0.0}, hi = {2.0, 1.0};
  fido::DiscreteQLearnerConfig c = make_config(1, fido::action_grid(lo, hi, 4));
  fido::DiscreteQLearner q(c);
  EXPECT_EQ(q.stats().actions, 16u);
  const auto a = q.choose_action({0.0});
  ASSERT_EQ(a.size(), 2u);
  EXPECT_TRUE(a[0] >= -2.0 && a[0] <= 2.0 && a[1] >= 0.0 && a[1] <= 1.0);
}

// ------------------------------------------------------------------------------------------------
// stats()

TEST(DiscreteQLearnerStats, FreshLearner) {
  const fido::DiscreteQLearnerConfig c = small_config();
  fido::DiscreteQLearner q(c);
  const fido::LearnerStats s = q.stats();
  EXPECT_EQ(s.actions, 9u);
  EXPECT_EQ(s.wires, 0u);
  ASSERT_EQ(c.hidden_layers.size(), 1u);
  EXPECT_EQ(s.hidden_neurons, c.hidden_layers.front());
  EXPECT_EQ(s.rewards, 0u);
  EXPECT_EQ(s.replay_size, 0u);
  EXPECT_EQ(s.architecture_changes, 0u);
  EXPECT_EQ(s.temperature, c.temperature);
  EXPECT_GT(s.temperature, 0.0);
}

TEST(DiscreteQLearnerStats, CountsRewardsAndFillsReplayToCapacity) {
  fido::DiscreteQLearnerConfig c = small_config();
  c.replay_capacity = 20;
  fido::DiscreteQLearner q(c);
  fido::Rng world(9);
  for (std::size_t i = 1; i <= 60; ++i) {
    q.choose_action(random_state(world, 2));
    q.reward(world.uniform(-1, 1), random_state(world, 2));
    const fido::LearnerStats s = q.stats();
    ASSERT_EQ(s.rewards, i);
    ASSERT_EQ(s.replay_size, std::min<std::size_t>(i, 20));
    ASSERT_GT(s.temperature, 0.0);
    ASSERT_TRUE(std::isfinite(s.uncertainty) && s.uncertainty >= 0.0) << s.uncertainty;
    ASSERT_EQ(s.hidden_neurons, c.hidden_layers.front());
    ASSERT_EQ(s.actions, 9u);
  }
  EXPECT_THROW(q.reward(0.0, {0.0, 0.0}), std::invalid_argument);
  EXPECT_EQ(q.stats().rewards, 60u);
}

TEST(DiscreteQLearnerStats, HiddenNeuronsFollowTheConfig) {
  fido::DiscreteQLearnerConfig c = small_config();
  c.hidden_layers = {5, 7};
  EXPECT_EQ(fido::DiscreteQLearner(c).stats().hidden_neurons, 12u);
  c.experience_replay = false;
  fido::DiscreteQLearner q(c);
  drive(q, 2, 1, 10);
  EXPECT_EQ(q.stats().replay_size, 0u);
  EXPECT_EQ(q.stats().rewards, 10u);
}

// The contract takes any finite reward. Rewards of 1e200 overflow the squared TD error; the learner
// must not end up with NaN or infinity inside it, which would also make to_bytes() write a model
// that from_bytes() refuses. Rejecting such a reward with std::invalid_argument is acceptable.
TEST(DiscreteQLearnerHugeRewards, DoNotPoisonTheLearner) {
  const fido::DiscreteQLearnerConfig c = small_config();
  fido::DiscreteQLearner q(c);
  for (int i = 0; i < 12; ++i) {
    q.choose_action({0.1, 0.2});
    try {
      q.reward(i % 2 == 0 ? 1e200 : -1e200, {0.2, 0.1});
    } catch (const std::invalid_argument&) {
      q.reward(0.0, {0.2, 0.1});  // rejected, still pending: reward it normally
    }
  }
  EXPECT_TRUE(std::isfinite(q.stats().uncertainty)) << q.stats().uncertainty;
  for (int i = 0; i < 20; ++i) {
    ASSERT_GE(index_of(q.choose_action({0.1 * i, 0.2}), c.actions), 0);
    q.reward(0.5, {0.0, 0.0});
  }
  EXPECT_NO_THROW(fido::DiscreteQLearner::from_bytes(q.to_bytes()));
}

// ------------------------------------------------------------------------------------------------
// reset(), copy, move

TEST(DiscreteQLearnerReset, BehavesAsNewlyConstructed) {
  fido::DiscreteQLearner trained(small_config(13));
  drive(trained, 2, 77, 100);
  trained.choose_action({0.1, 0.1});
  trained.reset();
  fido::DiscreteQLearner fresh(small_config(13));
  EXPECT_EQ(trained.stats().rewards, 0u);
  EXPECT_EQ(trained.stats().replay_size, 0u);
  EXPECT_THROW(trained.reward(0.0, {0.0, 0.0}), std::invalid_argument);
  EXPECT_EQ(trained.to_bytes(), fresh.to_bytes());
  expect_same_trace(drive(trained, 2, 5, 80), drive(fresh, 2, 5, 80));
  EXPECT_EQ(trained.config().actions, small_config().actions);
}

TEST(DiscreteQLearnerCopy, CloneContinuesIdentically) {
  fido::DiscreteQLearner original(small_config(3));
  drive(original, 2, 8, 50);
  fido::DiscreteQLearner clone(original);
  EXPECT_EQ(clone.to_bytes(), original.to_bytes());
  expect_same_trace(drive(original, 2, 9, 60), drive(clone, 2, 9, 60));
}

TEST(DiscreteQLearnerCopy, CloneIsIndependent) {
  fido::DiscreteQLearner original(small_config(3));
  fido::DiscreteQLearner twin(small_config(3));
  drive(original, 2, 8, 40);
  drive(twin, 2, 8, 40);
  {
    fido::DiscreteQLearner clone(original);
    drive(clone, 2, 12345, 60);
  }
  EXPECT_EQ(original.to_bytes(), twin.to_bytes());
  expect_same_trace(drive(original, 2, 9, 30), drive(twin, 2, 9, 30));
}

TEST(DiscreteQLearnerCopy, CopyAssignmentClones) {
  fido::DiscreteQLearner source(small_config(3));
  drive(source, 2, 8, 40);
  fido::DiscreteQLearner target(make_config(1, {{0.0}, {1.0}}, 50));
  drive(target, 1, 2, 10);
  target = source;
  EXPECT_EQ(target.to_bytes(), source.to_bytes());
  expect_same_trace(drive(source, 2, 9, 30), drive(target, 2, 9, 30));
  fido::DiscreteQLearner& alias = target;
  target = alias;
  EXPECT_EQ(target.to_bytes(), source.to_bytes());
}

TEST(DiscreteQLearnerMove, MovedLearnerContinues) {
  fido::DiscreteQLearner original(small_config(3));
  fido::DiscreteQLearner twin(small_config(3));
  drive(original, 2, 8, 30);
  drive(twin, 2, 8, 30);
  fido::DiscreteQLearner moved(std::move(original));
  expect_same_trace(drive(moved, 2, 9, 30), drive(twin, 2, 9, 30));
  fido::DiscreteQLearner assigned(make_config(1, {{0.0}}));
  assigned = std::move(moved);
  EXPECT_EQ(assigned.to_bytes(), twin.to_bytes());
  expect_same_trace(drive(assigned, 2, 10, 20), drive(twin, 2, 10, 20));
}

TEST(DiscreteQLearnerDeterminism, SameSeedSameRunDifferentSeedDifferentRun) {
  fido::DiscreteQLearner a(small_config(42)), b(small_config(42)), c(small_config(43));
  const Trace ta = drive(a, 2, 1, 60), tb = drive(b, 2, 1, 60), tc = drive(c, 2, 1, 60);
  expect_same_trace(ta, tb);
  EXPECT_NE(ta.chosen, tc.chosen);
}

}  // namespace

// Regression: levels^dims was never checked, so a big grid overflowed the reserve() and then grew
// until memory ran out.
TEST(ActionGridBounds, RefusesMoreThan65536Actions) {
  const std::vector<double> lo(8, 0.0), hi(8, 1.0);
  EXPECT_THROW(fido::action_grid(lo, hi, 5), std::invalid_argument);  // 390625 actions
  const std::vector<double> lo64(64, 0.0), hi64(64, 1.0);
  EXPECT_THROW(fido::action_grid(lo64, hi64, 1000), std::invalid_argument);  // would overflow
  EXPECT_EQ(fido::action_grid(std::vector<double>(4, 0.0), std::vector<double>(4, 1.0), 16).size(),
            65536u);
}
