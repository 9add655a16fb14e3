// What only the DiscreteQLearner has, and action_grid(): the action set, exploration, config
// validation, its stats, and a small learning check. The Learner contract it shares with the other
// learners (calls, bad calls, reset, copy, move) is learner_contract_test.cpp.
#include "fido/discrete_q_learner.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <set>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "fido/learner.h"
#include "fido/rng.h"
#include "support/drive.h"

namespace {

using fido::testing::bits;
using fido::testing::drive;
using fido::testing::random_state;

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

// The index of `action` in `actions` (compared bit for bit), or -1.
long index_of(const std::vector<double>& action, const Actions& actions) {
  for (std::size_t i = 0; i < actions.size(); ++i) {
    if (bits(actions[i]) == bits(action)) return static_cast<long>(i);
  }
  return -1;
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

// ------------------------------------------------------------------------------------------------
// reset()

TEST(DiscreteQLearnerReset, KeepsTheActionSet) {
  fido::DiscreteQLearner q(small_config(13));
  drive(q, 2, 77, 20);
  q.reset();
  EXPECT_EQ(q.config().actions, small_config().actions);
  EXPECT_EQ(q.stats().actions, 9u);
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
