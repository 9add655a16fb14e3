// What only the ControlSystem has, as a robot program uses it: the action box, config
// validation, its stats, learn() and adapt_architecture(). The Learner contract it shares with the
// other learners (calls, bad calls, reset, copy, move) is learner_contract_test.cpp.
#include "fido/control_system.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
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

fido::ControlSystemConfig make_config(std::size_t state_dims, std::vector<double> action_min,
                                      std::vector<double> action_max, std::uint64_t seed = 7) {
  fido::ControlSystemConfig c;
  c.state_dims = state_dims;
  c.action_min = std::move(action_min);
  c.action_max = std::move(action_max);
  c.seed = seed;
  return c;
}

fido::ControlSystemConfig small_config(std::uint64_t seed = 7) {
  return make_config(2, {-1.0}, {1.0}, seed);
}

void expect_inside(const std::vector<double>& action, const fido::ControlSystemConfig& c,
                   const char* what, int step) {
  ASSERT_EQ(action.size(), c.action_min.size()) << what << " at step " << step;
  for (std::size_t d = 0; d < action.size(); ++d) {
    ASSERT_TRUE(action[d] >= c.action_min[d] && action[d] <= c.action_max[d])
        << what << " at step " << step << ": action[" << d << "] = " << action[d] << " is outside ["
        << c.action_min[d] << ", " << c.action_max[d] << "]";
  }
}

// ------------------------------------------------------------------------------------------------
// The action box

struct Box {
  const char* name;
  std::vector<double> min, max;
};

class ControlSystemBox : public ::testing::TestWithParam<Box> {};

TEST_P(ControlSystemBox, EveryActionLiesInsideTheBox) {
  const Box& box = GetParam();
  for (std::uint64_t seed : {1u, 2u}) {
    fido::ControlSystemConfig c = make_config(3, box.min, box.max, seed);
    c.architecture_interval = 25;  // let the architecture search change the model a few times
    fido::ControlSystem cs(c);
    fido::Rng world(100 + seed);
    std::vector<double> state = random_state(world, 3);
    for (int i = 0; i < 150; ++i) {
      expect_inside(cs.choose_action(state), c, "choose_action", i);
      expect_inside(cs.best_action(state), c, "best_action", i);
      // States far outside the usual range as well: the box must hold whatever the network says.
      const std::vector<double> far = {world.uniform(-50, 50), world.uniform(-1e3, 1e3), 0.0};
      expect_inside(cs.best_action(far), c, "best_action(far)", i);
      const double r = world.uniform(-1.0, 1.0);
      state = random_state(world, 3);
      cs.reward(r, state);
    }
  }
}

INSTANTIATE_TEST_SUITE_P(
    Boxes, ControlSystemBox,
    ::testing::Values(Box{"Unit", {0.0}, {1.0}}, Box{"Asymmetric", {-3.0}, {100.0}},
                      Box{"Negative", {-7.5}, {-7.25}}, Box{"Tiny", {1.0}, {1.0 + 1e-9}},
                      Box{"TinyFarFromZero", {1e6}, {1e6 + 1e-6}}, Box{"Huge", {-1e12}, {1e15}},
                      Box{"VeryHuge", {-1e300}, {1e300}}, Box{"TwoDims", {-1.0, 0.0}, {1.0, 360.0}},
                      Box{"ThreeDimsMixed", {-5.0, 1e-3, -1e9}, {-4.0, 2e-3, 1e9}},
                      Box{"FourDims", {-1.0, -2.0, -3.0, 1e-12}, {1.0, 0.0, 300.0, 2e-12}}),
    [](const ::testing::TestParamInfo<Box>& p) { return std::string(p.param.name); });

// The box's width max - min overflows to infinity although both bounds are finite and valid.
TEST(ControlSystemBoxEdge, ActionsStayInsideABoxWiderThanTheLargestDouble) {
  const double big = std::numeric_limits<double>::max();
  fido::ControlSystemConfig c = make_config(1, {-big}, {big}, 3);
  fido::ControlSystem cs(c);
  fido::Rng world(5);
  for (int i = 0; i < 60; ++i) {
    const std::vector<double> s = {world.uniform(-1, 1)};
    expect_inside(cs.choose_action(s), c, "choose_action", i);
    expect_inside(cs.best_action(s), c, "best_action", i);
    cs.reward(world.uniform(-1, 1), {world.uniform(-1, 1)});
  }
}

// A fresh learner explores at the ceiling temperature, so its actions must cover a good part of
// the box, whatever the box's units. Widths are computed as max/2 - min/2 so that they cannot
// overflow.
double explored_fraction(const std::vector<double>& min, const std::vector<double>& max) {
  fido::ControlSystemConfig c = make_config(1, min, max, 4);
  c.experience_replay = false;
  c.architecture_search = false;
  fido::ControlSystem cs(c);
  double lo = max[0], hi = min[0];
  for (int i = 0; i < 100; ++i) {
    const double a = cs.choose_action({0.0})[0];
    lo = std::min(lo, a);
    hi = std::max(hi, a);
    cs.reward(0.0, {0.0});
  }
  return (hi / 2 - lo / 2) / (max[0] / 2 - min[0] / 2);
}

TEST(ControlSystemBoxEdge, ActionsSpreadOverTheBoxWhileExploring) {
  EXPECT_GT(explored_fraction({10.0}, {20.0}), 0.2);
  EXPECT_GT(explored_fraction({-3.0}, {100.0}), 0.2);
  EXPECT_GT(explored_fraction({1e6}, {1e6 + 1e-3}), 0.2);
  EXPECT_GT(explored_fraction({-1e300}, {1e300}), 0.2);
}

// Both bounds are finite and min < max, so validate() accepts the box, but max - min overflows
// to infinity. Either the config is rejected (naming the box) or the actions spread over it; what
// must not happen is every action collapsing onto action_max.
TEST(ControlSystemBoxEdge, ActionsSpreadOverABoxWiderThanTheLargestDouble) {
  const double big = std::numeric_limits<double>::max();
  try {
    fido::ControlSystemConfig c = make_config(1, {-big}, {big}, 4);
    c.validate();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("action_m"), std::string::npos) << e.what();
    return;
  }
  EXPECT_GT(explored_fraction({-big}, {big}), 0.2);
  EXPECT_GT(explored_fraction({-1e308}, {1e308}), 0.2);
}

// ------------------------------------------------------------------------------------------------
// learn()'s bad calls throw std::invalid_argument and change nothing (the fixture's learner has a
// history)

class ControlSystemBadCall : public ::testing::Test {
 protected:
  void SetUp() override { drive(cs_, 2, 11, 30); }
  // Runs `call`, which must throw std::invalid_argument, and checks that the model is unchanged.
  template <class F>
  void expect_rejected(F call, const char* what) {
    const std::vector<std::uint8_t> before = cs_.to_bytes();
    EXPECT_THROW(call(), std::invalid_argument) << what;
    EXPECT_EQ(cs_.to_bytes(), before) << what << " changed the learner";
  }
  fido::ControlSystem cs_{small_config()};
};

// ------------------------------------------------------------------------------------------------
// Config validation

// Constructing with `c` must throw std::invalid_argument whose message names one of `fields`.
void expect_bad_config(const fido::ControlSystemConfig& c, std::vector<std::string> fields,
                       const std::string& what) {
  try {
    fido::ControlSystem cs(c);
    ADD_FAILURE() << what << ": no exception";
  } catch (const std::invalid_argument& e) {
    const std::string message = e.what();
    bool named = false;
    for (const auto& f : fields) named = named || message.find(f) != std::string::npos;
    EXPECT_TRUE(named) << what << ": message \"" << message << "\" does not name "
                       << fields.front();
  } catch (const std::exception& e) {
    ADD_FAILURE() << what << ": threw something other than std::invalid_argument: " << e.what();
  }
  EXPECT_THROW(c.validate(), std::invalid_argument) << what << ": validate() accepts it";
}

TEST(ControlSystemConfigValidation, DefaultsWithABoxAreValid) {
  EXPECT_NO_THROW(small_config().validate());
  EXPECT_NO_THROW(fido::ControlSystem cs(small_config()));
}

TEST(ControlSystemConfigValidation, RejectsBadBoxes) {
  expect_bad_config(make_config(2, {}, {}), {"action_min", "action_max"}, "empty box");
  expect_bad_config(make_config(2, {0.0}, {}), {"action_min", "action_max"}, "max missing");
  expect_bad_config(make_config(2, {}, {1.0}), {"action_min", "action_max"}, "min missing");
  expect_bad_config(make_config(2, {0.0, 0.0}, {1.0}), {"action_min", "action_max"},
                    "2 mins, 1 max");
  expect_bad_config(make_config(2, {0.0}, {1.0, 1.0}), {"action_min", "action_max"},
                    "1 min, 2 maxes");
  expect_bad_config(make_config(2, {1.0}, {1.0}), {"action_max", "action_min"}, "min == max");
  expect_bad_config(make_config(2, {2.0}, {1.0}), {"action_max", "action_min"}, "min > max");
  expect_bad_config(make_config(2, {0.0, 2.0}, {1.0, -2.0}), {"action_max[1]", "action_min[1]"},
                    "second dimension inverted");
  expect_bad_config(make_config(2, {kNaN}, {1.0}), {"action_min"}, "NaN min");
  expect_bad_config(make_config(2, {0.0}, {kNaN}), {"action_max"}, "NaN max");
  expect_bad_config(make_config(2, {-kInf}, {1.0}), {"action_min"}, "infinite min");
  expect_bad_config(make_config(2, {0.0}, {kInf}), {"action_max"}, "infinite max");
  expect_bad_config(make_config(2, {0.0, 0.0}, {1.0, kNaN}), {"action_max[1]"}, "NaN in dim 1");
}

TEST(ControlSystemConfigValidation, RejectsZeroStateDims) {
  expect_bad_config(make_config(0, {0.0}, {1.0}), {"state_dims"}, "state_dims 0");
}

TEST(ControlSystemConfigValidation, RejectsBadFieldsAndNamesThem) {
  struct Case {
    const char* field;
    void (*edit)(fido::ControlSystemConfig&);
  };
  const Case cases[] = {
      {"learning_rate", [](fido::ControlSystemConfig& c) { c.learning_rate = 0.0; }},
      {"learning_rate", [](fido::ControlSystemConfig& c) { c.learning_rate = 1.5; }},
      {"learning_rate", [](fido::ControlSystemConfig& c) { c.learning_rate = kNaN; }},
      {"discount", [](fido::ControlSystemConfig& c) { c.discount = 1.0; }},
      {"discount", [](fido::ControlSystemConfig& c) { c.discount = -0.1; }},
      {"discount", [](fido::ControlSystemConfig& c) { c.discount = kNaN; }},
      {"temperature_floor", [](fido::ControlSystemConfig& c) { c.temperature_floor = 0.0; }},
      {"temperature_floor", [](fido::ControlSystemConfig& c) { c.temperature_floor = kNaN; }},
      {"temperature_ceiling", [](fido::ControlSystemConfig& c) { c.temperature_ceiling = 0.001; }},
      {"temperature_scale", [](fido::ControlSystemConfig& c) { c.temperature_scale = 0.0; }},
      {"fixed_temperature", [](fido::ControlSystemConfig& c) { c.fixed_temperature = -1.0; }},
      {"replay_m",
       [](fido::ControlSystemConfig& c) {
         c.replay_min = 30;
         c.replay_max = 10;
       }},
      {"replay_capacity", [](fido::ControlSystemConfig& c) { c.replay_capacity = 0; }},
      {"replay_half_life", [](fido::ControlSystemConfig& c) { c.replay_half_life = 0.0; }},
      {"replay_scale", [](fido::ControlSystemConfig& c) { c.replay_scale = kInf; }},
      {"architecture_interval", [](fido::ControlSystemConfig& c) { c.architecture_interval = 0; }},
      {"hidden_layers", [](fido::ControlSystemConfig& c) { c.hidden_layers = {100}; }},
      {"hidden_layers",
       [](fido::ControlSystemConfig& c) {
         c.hidden_layers = {12, 2};
       }},
      {"wires", [](fido::ControlSystemConfig& c) { c.wires = 40; }},
      {"min_wires", [](fido::ControlSystemConfig& c) { c.min_wires = 0; }},
      {"min_hidden", [](fido::ControlSystemConfig& c) { c.min_hidden = 0; }},
      {"smoothing", [](fido::ControlSystemConfig& c) { c.smoothing = -1.0; }},
      {"interpolation_k", [](fido::ControlSystemConfig& c) { c.interpolation_k = 0.0; }},
      {"wire_step_size", [](fido::ControlSystemConfig& c) { c.wire_step_size = kNaN; }},
      {"wire_action_step_size", [](fido::ControlSystemConfig& c) { c.wire_action_step_size = 0.0; }},
      {"network_steps", [](fido::ControlSystemConfig& c) { c.network_steps = 0; }},
      {"local_spread", [](fido::ControlSystemConfig& c) { c.local_spread = -0.5; }},
      {"spsa_sample", [](fido::ControlSystemConfig& c) { c.spsa_sample = 1; }},
      {"spsa_epochs", [](fido::ControlSystemConfig& c) { c.spsa_epochs = 0; }},
      {"spsa_gain", [](fido::ControlSystemConfig& c) { c.spsa_gain = 0.0; }},
      {"spsa_perturbation", [](fido::ControlSystemConfig& c) { c.spsa_perturbation = 0.5; }},
      {"hidden_activation",
       [](fido::ControlSystemConfig& c) {
         c.hidden_activation = static_cast<fido::nn::Activation>(200);
       }},
  };
  for (const Case& k : cases) {
    fido::ControlSystemConfig c = small_config();
    k.edit(c);
    expect_bad_config(c, {k.field}, k.field);
  }
}

TEST(ControlSystemConfigValidation, MessageGivesTheBadValue) {
  fido::ControlSystemConfig c = small_config();
  c.learning_rate = 1.5;
  try {
    c.validate();
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("1.5"), std::string::npos) << e.what();
  }
}

// ------------------------------------------------------------------------------------------------
// stats()

TEST(ControlSystemStats, FreshLearner) {
  fido::ControlSystemConfig c = make_config(3, {0.0, 0.0}, {1.0, 1.0});
  fido::ControlSystem cs(c);
  const fido::LearnerStats s = cs.stats();
  EXPECT_EQ(s.rewards, 0u);
  EXPECT_EQ(s.replay_size, 0u);
  EXPECT_EQ(s.architecture_changes, 0u);
  EXPECT_EQ(s.wires, c.initial_wires());
  EXPECT_EQ(s.wires, 6u);  // 2 * action_dims + 2
  ASSERT_EQ(c.hidden_layers.size(), 1u);
  EXPECT_EQ(s.hidden_neurons, c.hidden_layers.front());
  EXPECT_EQ(s.actions, 0u);
  EXPECT_GT(s.temperature, 0.0);
  EXPECT_EQ(s.temperature, cs.temperature());
  EXPECT_EQ(s.uncertainty, cs.uncertainty());
}

TEST(ControlSystemStats, TemperatureStaysInItsBoundsAndMatchesTheAccessors) {
  const fido::ControlSystemConfig c = small_config();
  fido::ControlSystem cs(c);
  fido::Rng world(9);
  for (std::size_t i = 1; i <= 60; ++i) {
    cs.choose_action(random_state(world, 2));
    cs.reward(world.uniform(-1, 1), random_state(world, 2));
    const fido::LearnerStats s = cs.stats();
    ASSERT_GT(s.wires, 0u);
    ASSERT_GE(s.temperature, c.temperature_floor);
    ASSERT_LE(s.temperature, c.temperature_ceiling);
    ASSERT_EQ(s.temperature, cs.temperature());
    ASSERT_EQ(s.uncertainty, cs.uncertainty());
  }
}

TEST(ControlSystemStats, ArchitectureStaysWithinItsBounds) {
  fido::ControlSystemConfig c = small_config(21);
  c.architecture_interval = 10;
  c.min_hidden = 6;
  c.max_hidden = 16;
  c.min_wires = 3;
  c.max_wires = 8;
  fido::ControlSystem cs(c);
  fido::Rng world(4);
  for (int i = 0; i < 200; ++i) {
    cs.choose_action(random_state(world, 2));
    cs.reward(world.uniform(-1, 1), random_state(world, 2));
    const fido::LearnerStats s = cs.stats();
    ASSERT_GE(s.hidden_neurons, 6u);
    ASSERT_LE(s.hidden_neurons, 16u);
    ASSERT_GE(s.wires, 3u);
    ASSERT_LE(s.wires, 8u);
    ASSERT_LE(s.architecture_changes, static_cast<std::uint64_t>((i + 1) / 10));
  }
}

TEST(ControlSystemStats, FixedTemperatureIsReported) {
  fido::ControlSystemConfig c = small_config();
  c.adaptive_temperature = false;
  c.fixed_temperature = 0.3;
  fido::ControlSystem cs(c);
  EXPECT_EQ(cs.stats().temperature, 0.3);
  drive(cs, 2, 1, 10);
  EXPECT_EQ(cs.stats().temperature, 0.3);
}

TEST(ControlSystemStats, NoReplayMemoryWhenReplayAndSearchAreOff) {
  fido::ControlSystemConfig c = small_config();
  c.experience_replay = false;
  c.architecture_search = false;
  fido::ControlSystem cs(c);
  drive(cs, 2, 1, 20);
  EXPECT_EQ(cs.stats().replay_size, 0u);
  EXPECT_EQ(cs.stats().rewards, 20u);
}

// ------------------------------------------------------------------------------------------------
// reset()

TEST(ControlSystemReset, KeepsTheConfigAndTheInitialWires) {
  fido::ControlSystemConfig c = make_config(2, {-2.0}, {3.0}, 99);
  c.replay_capacity = 32;
  c.wires = 5;
  fido::ControlSystem cs(c);
  drive(cs, 2, 1, 10);
  cs.reset();
  EXPECT_EQ(cs.config().seed, 99u);
  EXPECT_EQ(cs.config().replay_capacity, 32u);
  EXPECT_EQ(cs.config().action_max, std::vector<double>{3.0});
  EXPECT_EQ(cs.stats().wires, 5u);
}

}  // namespace

// Regression: each work count was bounded but their product was not, so a config (or a model file
// with a repaired checksum) could make one reward() run for hours.
TEST(ControlSystemConfigBounds, RejectsAProductOfWorkCountsThatWouldNeverFinish) {
  fido::ControlSystemConfig c;
  c.state_dims = 1;
  c.action_min = {0.0};
  c.action_max = {1.0};
  c.replay_min = 1;
  c.replay_max = 4096;
  c.wire_steps = 1000;
  c.max_wires = 1024;
  try {
    c.validate();
    FAIL() << "accepted a config whose reward() would take ~4e9 wire steps";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("replay_max"), std::string::npos) << e.what();
  }
  c.replay_max = 64;
  c.wire_steps = 8;
  c.max_wires = 16;
  EXPECT_NO_THROW(c.validate());
}

// ------------------------------------------------------------------------------------------------
// learn(): an experience the caller observed

TEST_F(ControlSystemBadCall, LearnRejectsBadExperiences) {
  const std::vector<double> s = {0.1, 0.2}, a = {0.3}, a2 = {0.3, 0.1}, none;
  for (double bad : {kNaN, kInf, -kInf}) {
    expect_rejected([&] { cs_.learn(std::vector<double>{bad, 0.2}, a, 0.5, s); }, "learn(non-finite state)");
    expect_rejected([&] { cs_.learn(s, std::vector<double>{bad}, 0.5, s); }, "learn(non-finite action)");
    expect_rejected([&] { cs_.learn(s, a, bad, s); }, "learn(non-finite reward)");
    expect_rejected([&] { cs_.learn(s, a, 0.5, std::vector<double>{0.0, bad}); }, "learn(non-finite new_state)");
  }
  expect_rejected([&] { cs_.learn(none, a, 0.5, s); }, "learn(empty state)");
  expect_rejected([&] { cs_.learn(s, a2, 0.5, s); }, "learn(2 action values)");
  expect_rejected([&] { cs_.learn(s, none, 0.5, s); }, "learn(empty action)");
  expect_rejected([&] { cs_.learn(s, a, 2 * fido::kMaxRewardMagnitude, s); }, "learn(huge reward)");
}

// learn() on the action choose_action() returned is the same learning as reward(), up to the
// rounding of the action's trip out of the box's units and back.
TEST(ControlSystemLearn, LearningTheChosenActionMatchesReward) {
  for (std::uint64_t seed = 1; seed <= 5; ++seed) {
    fido::ControlSystem by_reward(small_config(seed)), by_learn(small_config(seed));
    for (int i = 0; i < 40; ++i) {
      const std::vector<double> s = {0.1 * (i % 7), 0.3 - 0.05 * (i % 5)};
      const std::vector<double> next = {s[1], s[0]};
      const double r = s[0] > s[1] ? 0.5 : -0.5;
      const auto a = by_reward.choose_action(s);
      const auto b = by_learn.choose_action(s);
      ASSERT_EQ(a.size(), b.size());
      for (std::size_t d = 0; d < a.size(); ++d) ASSERT_NEAR(a[d], b[d], 1e-9) << "step " << i;
      by_reward.reward(r, next);
      by_learn.learn(s, b, r, next);
    }
    EXPECT_EQ(by_learn.stats().rewards, by_reward.stats().rewards);
    for (double x : {0.0, 0.3, 0.6}) {
      const auto a = by_reward.best_action({x, 0.1}), b = by_learn.best_action({x, 0.1});
      for (std::size_t d = 0; d < a.size(); ++d) EXPECT_NEAR(a[d], b[d], 1e-6) << "seed " << seed;
    }
  }
}

// An action outside the box is learned as the box's nearest action, which is what the robot did.
TEST(ControlSystemLearn, ActionsOutsideTheBoxAreClamped) {
  fido::ControlSystem outside(small_config()), edge(small_config());
  const std::vector<double> s = {0.2, 0.1};
  const auto& c = outside.config();
  outside.learn(s, std::vector<double>{c.action_max[0] + 5.0}, 0.5, s);
  edge.learn(s, std::vector<double>{c.action_max[0]}, 0.5, s);
  EXPECT_EQ(outside.to_bytes(), edge.to_bytes());
}

// learn() leaves the pending action: a later reward() still rewards it.
TEST(ControlSystemLearn, KeepsThePendingAction) {
  fido::ControlSystem cs(small_config());
  cs.choose_action({0.2, 0.2});
  cs.learn(std::vector<double>{0.1, 0.1}, std::vector<double>{cs.config().action_min[0]}, -0.5, std::vector<double>{0.1, 0.1});
  EXPECT_NO_THROW(cs.reward(0.5, {0.0, 0.0}));
  EXPECT_EQ(cs.stats().rewards, 2u);
}

// ------------------------------------------------------------------------------------------------
// adapt_architecture(): the architecture step outside reward()

// A learner that takes its architecture steps itself, right after every architecture_interval-th
// reward, learns exactly what one that lets reward() take them does.
TEST(ControlSystemAdaptArchitecture, DeferredStepsMatchTheStepsInsideReward) {
  // Several seeds, because whether an SPSA step changes the shape depends on the seed and on how
  // much was replayed, and the comparison means most where it does. With the default 48-96
  // replays no step in these 120 rewards changes the shape; with 16-64 some do.
  std::size_t changes = 0;
  for (std::uint64_t seed = 1; seed <= 6; ++seed) {
    fido::ControlSystemConfig inside = small_config(seed);
    inside.architecture_interval = 20;
    inside.replay_min = 16;
    inside.replay_max = 64;
    fido::ControlSystemConfig deferred = inside;
    deferred.architecture_search = false;
    fido::ControlSystem a(inside), b(deferred);
    fido::Rng env(9);
    for (int i = 1; i <= 120; ++i) {
      const std::vector<double> s = random_state(env, 2), next = random_state(env, 2);
      const double r = env.uniform(-1.0, 1.0);
      a.choose_action(s);
      b.choose_action(s);
      a.reward(r, next);
      b.reward(r, next);
      if (i % 20 == 0) b.adapt_architecture();
    }
    EXPECT_EQ(a.stats().hidden_neurons, b.stats().hidden_neurons) << "seed " << seed;
    EXPECT_EQ(a.stats().wires, b.stats().wires) << "seed " << seed;
    EXPECT_EQ(a.stats().architecture_changes, b.stats().architecture_changes) << "seed " << seed;
    changes += a.stats().architecture_changes;
    for (double x : {-0.8, -0.2, 0.3, 0.9}) {
      EXPECT_EQ(bits(a.best_action({x, -x})), bits(b.best_action({x, -x}))) << "seed " << seed << ", " << x;
    }
  }
  EXPECT_GT(changes, 0u) << "the test needs the shape to change";
}

TEST(ControlSystemAdaptArchitecture, DoesNothingBeforeTheMemoryHoldsASample) {
  fido::ControlSystem cs(small_config());
  const auto before = cs.to_bytes();
  EXPECT_FALSE(cs.adapt_architecture());
  EXPECT_EQ(cs.to_bytes(), before);
}
