// The public ControlSystem API as a robot program uses it: calling conventions, the action box,
// argument and config validation, stats(), reset(), copy and move.
#include "fido/control_system.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <span>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "fido/learner.h"
#include "fido/rng.h"
#include "fido/scalar.h"

#include "api/run_isolated.h"

namespace {
#if defined(FIDO_TEST_CAN_FORK)
using fido::testing::run_isolated;
#endif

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

std::vector<double> random_state(fido::Rng& rng, std::size_t dims) {
  std::vector<double> s(dims);
  for (double& v : s) v = rng.uniform(-1.0, 1.0);
  return s;
}

// The exact bit patterns, so that -0.0 != 0.0 and NaN == NaN of the same payload.
std::vector<std::uint64_t> bits(const std::vector<double>& values) {
  std::vector<std::uint64_t> out;
  out.reserve(values.size());
  for (double v : values) out.push_back(std::bit_cast<std::uint64_t>(v));
  return out;
}

// What a learner did over a run of steps: every chosen and every greedy action, in order.
struct Trace {
  std::vector<std::vector<std::uint64_t>> chosen, best;
};

// Drives `learner` for `steps` choose_action/best_action/reward rounds with inputs drawn from
// `input_seed`, so that two learners given the same seed see the same world.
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
// Calling conventions

TEST(ControlSystemCalls, VectorSpanAndBracedListGiveTheSameActions) {
  fido::ControlSystem by_vector(small_config());
  fido::ControlSystem by_list(small_config());
  fido::ControlSystem by_span(small_config());
  const std::vector<double> s = {0.5, 0.2};
  const std::vector<double> next = {-0.1, 0.3};
  for (int i = 0; i < 5; ++i) {
    const std::vector<double> a = by_vector.choose_action(s);
    const std::vector<double> b = by_list.choose_action({0.5, 0.2});
    const std::vector<double> c = by_span.choose_action(std::span<const double>(s));
    ASSERT_EQ(a.size(), 1u);
    EXPECT_EQ(bits(a), bits(b));
    EXPECT_EQ(bits(a), bits(c));
    EXPECT_EQ(bits(by_vector.best_action(s)), bits(by_list.best_action({0.5, 0.2})));
    by_vector.reward(0.25, next);
    by_list.reward(0.25, {-0.1, 0.3});
    by_span.reward(0.25, std::span<const double>(next));
  }
  EXPECT_EQ(by_vector.stats().rewards, 5u);
  EXPECT_EQ(by_vector.to_bytes(), by_list.to_bytes());
  EXPECT_EQ(by_vector.to_bytes(), by_span.to_bytes());
}

TEST(ControlSystemCalls, WorkThroughLearnerReference) {
  fido::ControlSystem direct(small_config());
  fido::ControlSystem behind(small_config());
  fido::Learner& learner = behind;
  const std::vector<double> s = {0.5, 0.2};
  for (int i = 0; i < 5; ++i) {
    EXPECT_EQ(bits(learner.choose_action({0.5, 0.2})), bits(direct.choose_action(s)));
    EXPECT_EQ(bits(learner.best_action({0.5, 0.2})), bits(direct.best_action(s)));
    learner.reward(-0.5, {0.1, 0.1});
    direct.reward(-0.5, {0.1, 0.1});
  }
  const std::vector<double> v = {0.0, -0.7};
  EXPECT_EQ(bits(learner.choose_action(v)), bits(direct.choose_action(v)));
  EXPECT_EQ(bits(learner.best_action(v)), bits(direct.best_action(v)));
  learner.reward(1.0, v);
  direct.reward(1.0, v);
  EXPECT_EQ(learner.stats().rewards, 6u);
  EXPECT_EQ(behind.to_bytes(), direct.to_bytes());
}

TEST(ControlSystemCalls, BestActionChangesNothing) {
  fido::ControlSystem cs(small_config());
  drive(cs, 2, 3, 20);
  const auto before = cs.to_bytes();
  const auto first = cs.best_action({0.3, -0.3});
  for (int i = 0; i < 5; ++i) EXPECT_EQ(bits(cs.best_action({0.3, -0.3})), bits(first));
  EXPECT_EQ(cs.to_bytes(), before);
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
// Bad calls throw std::invalid_argument and change nothing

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

TEST_F(ControlSystemBadCall, WrongStateDimension) {
  const std::vector<double> none, one = {0.1}, three = {0.1, 0.2, 0.3};
  expect_rejected([&] { cs_.choose_action(none); }, "choose_action({})");
  expect_rejected([&] { cs_.choose_action(one); }, "choose_action(1 value)");
  expect_rejected([&] { cs_.choose_action(three); }, "choose_action(3 values)");
  expect_rejected([&] { cs_.choose_action({0.1, 0.2, 0.3}); }, "choose_action braced 3 values");
  expect_rejected([&] { (void)cs_.best_action(one); }, "best_action(1 value)");
  expect_rejected([&] { (void)cs_.best_action(three); }, "best_action(3 values)");
  cs_.choose_action({0.0, 0.0});
  expect_rejected([&] { cs_.reward(0.5, one); }, "reward(new_state of 1 value)");
  expect_rejected([&] { cs_.reward(0.5, three); }, "reward(new_state of 3 values)");
  expect_rejected([&] { cs_.reward(0.5, none); }, "reward(empty new_state)");
}

TEST_F(ControlSystemBadCall, NonFiniteState) {
  for (double bad : {kNaN, kInf, -kInf}) {
    for (std::size_t i = 0; i < 2; ++i) {
      std::vector<double> s = {0.1, 0.2};
      s[i] = bad;
      expect_rejected([&] { cs_.choose_action(s); }, "choose_action(non-finite)");
      expect_rejected([&] { (void)cs_.best_action(s); }, "best_action(non-finite)");
    }
  }
}

// Regression: in a float build a finite double above FLT_MAX used to become inf in the cast to
// the internal scalar. It must be refused there, and stay legal where the scalar is double.
TEST_F(ControlSystemBadCall, StateBeyondTheScalarRange) {
  const double huge = std::nextafter(static_cast<double>(std::numeric_limits<float>::max()), kInf);
  for (double v : {huge, -huge, 1e300}) {
    if constexpr (std::is_same_v<fido::Scalar, float>) {
      expect_rejected([&] { cs_.choose_action({v, 0.0}); }, "choose_action(beyond FLT_MAX)");
      expect_rejected([&] { (void)cs_.best_action({0.0, v}); }, "best_action(beyond FLT_MAX)");
      cs_.choose_action({0.4, 0.4});
      expect_rejected([&] { cs_.reward(0.5, {v, 0.0}); }, "reward(new_state beyond FLT_MAX)");
      cs_.reward(0.5, {0.0, 0.0});
    } else {
      EXPECT_NO_THROW(cs_.choose_action({v, 0.0}));
      EXPECT_NO_THROW(cs_.reward(0.5, {0.0, 0.0}));
    }
  }
  const double largest = static_cast<double>(std::numeric_limits<float>::max());
  EXPECT_NO_THROW(cs_.choose_action({largest, -largest}));
  EXPECT_NO_THROW(cs_.reward(0.5, {0.0, 0.0}));
}

TEST_F(ControlSystemBadCall, NonFiniteRewardOrNewState) {
  cs_.choose_action({0.4, 0.4});
  for (double bad : {kNaN, kInf, -kInf}) {
    expect_rejected([&] { cs_.reward(bad, {0.0, 0.0}); }, "reward(non-finite reward)");
    expect_rejected([&] { cs_.reward(0.5, {bad, 0.0}); }, "reward(non-finite new_state[0])");
    expect_rejected([&] { cs_.reward(0.5, {0.0, bad}); }, "reward(non-finite new_state[1])");
  }
  // The pending action survived the rejected calls and is still rewarded normally.
  fido::ControlSystem twin(small_config());
  drive(twin, 2, 11, 30);
  twin.choose_action({0.4, 0.4});
  cs_.reward(0.5, {0.0, 0.0});
  twin.reward(0.5, {0.0, 0.0});
  EXPECT_EQ(cs_.to_bytes(), twin.to_bytes());
  EXPECT_EQ(cs_.stats().rewards, 31u);
}

TEST_F(ControlSystemBadCall, RewardBeyondTheLimit) {
  cs_.choose_action({0.4, 0.4});
  const double over = std::nextafter(fido::kMaxRewardMagnitude, kInf);
  expect_rejected([&] { cs_.reward(over, {0.0, 0.0}); }, "reward just above the limit");
  expect_rejected([&] { cs_.reward(-over, {0.0, 0.0}); }, "reward just below -limit");
  expect_rejected([&] { cs_.reward(1e300, {0.0, 0.0}); }, "reward 1e300");
  EXPECT_NO_THROW(cs_.reward(-fido::kMaxRewardMagnitude, {0.0, 0.0}));
}

// Rewards at the limit are legal, and must not overflow the model into NaN or infinity (which
// would also make to_bytes() write a model that from_bytes() refuses).
TEST(ControlSystemRewardLimit, RewardsAtTheLimitKeepTheModelFiniteAndLoadable) {
  fido::ControlSystem l(small_config());
  for (int i = 0; i < 40; ++i) {
    l.choose_action({0.1 * (i % 7), 0.2});
    l.reward(i % 2 == 0 ? fido::kMaxRewardMagnitude : -fido::kMaxRewardMagnitude, {0.2, 0.1});
  }
  EXPECT_TRUE(std::isfinite(l.stats().uncertainty)) << l.stats().uncertainty;
  EXPECT_NO_THROW(fido::ControlSystem::from_bytes(l.to_bytes()));
}

TEST_F(ControlSystemBadCall, RewardWithoutPendingAction) {
  // After the fixture's last reward nothing is pending.
  expect_rejected(
      [&] {
        cs_.reward(0.5, {0.0, 0.0});
      },
      "reward() after the pending one was consumed");
  cs_.choose_action({0.0, 0.0});
  cs_.reward(0.5, {0.0, 0.0});
  expect_rejected([&] { cs_.reward(0.5, {0.0, 0.0}); }, "second reward()");
}

TEST(ControlSystemBadCallFresh, RewardBeforeAnyChooseAction) {
  fido::ControlSystem cs(small_config());
  const auto before = cs.to_bytes();
  EXPECT_THROW(cs.reward(0.5, {0.0, 0.0}), std::invalid_argument);
  EXPECT_EQ(cs.to_bytes(), before);
  EXPECT_EQ(cs.stats().rewards, 0u);
  // A fresh learner rejects bad states too, without changing.
  EXPECT_THROW(cs.choose_action({kNaN, 0.0}), std::invalid_argument);
  EXPECT_THROW(cs.choose_action({0.0}), std::invalid_argument);
  EXPECT_EQ(cs.to_bytes(), before);
}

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

TEST(ControlSystemStats, CountsRewardsAndFillsReplayToCapacity) {
  fido::ControlSystemConfig c = small_config();
  c.replay_capacity = 16;
  fido::ControlSystem cs(c);
  fido::Rng world(9);
  for (std::size_t i = 1; i <= 60; ++i) {
    cs.choose_action(random_state(world, 2));
    cs.reward(world.uniform(-1, 1), random_state(world, 2));
    const fido::LearnerStats s = cs.stats();
    ASSERT_EQ(s.rewards, i);
    ASSERT_EQ(s.replay_size, std::min<std::size_t>(i, 16));
    ASSERT_GT(s.wires, 0u);
    ASSERT_GT(s.hidden_neurons, 0u);
    ASSERT_GE(s.temperature, c.temperature_floor);
    ASSERT_LE(s.temperature, c.temperature_ceiling);
    ASSERT_TRUE(std::isfinite(s.uncertainty) && s.uncertainty >= 0.0) << s.uncertainty;
    ASSERT_EQ(s.temperature, cs.temperature());
    ASSERT_EQ(s.uncertainty, cs.uncertainty());
  }
  // A rejected reward() is not counted.
  EXPECT_THROW(cs.reward(0.0, {0.0, 0.0}), std::invalid_argument);
  EXPECT_EQ(cs.stats().rewards, 60u);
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
// Huge rewards

#if defined(FIDO_TEST_CAN_FORK)

// The contract takes any finite reward. Rewards of 1e200 overflow a squared TD error; the learner
// must neither hang nor end up with NaN inside it (which would also make to_bytes() write a model
// that from_bytes() refuses). Rejecting such a reward with std::invalid_argument is acceptable.
TEST(ControlSystemHugeRewards, NeitherHangNorPoisonTheLearner) {
  for (bool replay : {true, false}) {
    for (bool alternate : {false, true}) {
      const std::string problem = run_isolated(
          [replay, alternate]() -> std::string {
            fido::ControlSystemConfig c = make_config(2, {-1.0, 0.0}, {1.0, 5.0}, 5);
            c.experience_replay = replay;
            fido::ControlSystem cs(c);
            for (int i = 0; i < 12; ++i) {
              cs.choose_action({0.1, 0.2});
              try {
                cs.reward(alternate && i % 2 == 1 ? -1e200 : 1e200, {0.2, 0.1});
              } catch (const std::invalid_argument&) {
                cs.reward(0.0, {0.2, 0.1});  // rejected, still pending: reward it normally
              }
            }
            const fido::LearnerStats s = cs.stats();
            if (!std::isfinite(s.uncertainty))
              return "uncertainty = " + std::to_string(s.uncertainty);
            if (!(std::isfinite(s.temperature) && s.temperature > 0)) {
              return "temperature = " + std::to_string(s.temperature);
            }
            for (int i = 0; i < 20; ++i) {
              const std::vector<double> a = cs.choose_action({0.1 * i, 0.2});
              if (!(a[0] >= -1.0 && a[0] <= 1.0 && a[1] >= 0.0 && a[1] <= 5.0)) {
                return "action " + std::to_string(a[0]) + ", " + std::to_string(a[1]);
              }
              cs.reward(0.5, {0.0, 0.0});
            }
            try {
              fido::ControlSystem::from_bytes(cs.to_bytes());
            } catch (const std::exception& e) {
              return std::string("its own model does not load: ") + e.what();
            }
            return "";
          },
          20);
      EXPECT_EQ(problem, "") << (replay ? "with" : "without") << " experience replay, rewards "
                             << (alternate ? "+-1e200" : "+1e200");
    }
  }
}
#endif

// ------------------------------------------------------------------------------------------------
// reset(), copy, move

TEST(ControlSystemReset, BehavesAsNewlyConstructed) {
  fido::ControlSystemConfig c = make_config(2, {-2.0, 0.0}, {2.0, 5.0}, 13);
  c.architecture_interval = 50;
  fido::ControlSystem trained(c);
  drive(trained, 2, 77, 120);         // past two architecture-search steps
  trained.choose_action({0.1, 0.1});  // leave an action pending: reset() forgets it too
  trained.reset();
  fido::ControlSystem fresh(c);
  EXPECT_EQ(trained.stats().rewards, 0u);
  EXPECT_EQ(trained.stats().replay_size, 0u);
  EXPECT_EQ(trained.stats().wires, fresh.stats().wires);
  EXPECT_EQ(trained.stats().hidden_neurons, fresh.stats().hidden_neurons);
  EXPECT_THROW(trained.reward(0.0, {0.0, 0.0}), std::invalid_argument);
  EXPECT_EQ(trained.to_bytes(), fresh.to_bytes());
  expect_same_trace(drive(trained, 2, 5, 80), drive(fresh, 2, 5, 80));
}

TEST(ControlSystemReset, KeepsTheConfig) {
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

TEST(ControlSystemCopy, CloneContinuesIdentically) {
  fido::ControlSystem original(small_config(3));
  drive(original, 2, 8, 70);
  fido::ControlSystem clone(original);
  EXPECT_EQ(clone.to_bytes(), original.to_bytes());
  expect_same_trace(drive(original, 2, 9, 60), drive(clone, 2, 9, 60));
}

TEST(ControlSystemCopy, CloneIsIndependent) {
  fido::ControlSystem original(small_config(3));
  fido::ControlSystem twin(small_config(3));  // never copied: what `original` must stay equal to
  drive(original, 2, 8, 40);
  drive(twin, 2, 8, 40);
  {
    fido::ControlSystem clone(original);
    drive(clone, 2, 12345, 60);  // a different world
    clone.reset();
  }
  EXPECT_EQ(original.to_bytes(), twin.to_bytes());
  expect_same_trace(drive(original, 2, 9, 30), drive(twin, 2, 9, 30));
}

TEST(ControlSystemCopy, CopyAssignmentClones) {
  fido::ControlSystem source(small_config(3));
  drive(source, 2, 8, 40);
  fido::ControlSystem target(make_config(1, {0.0, 0.0}, {1.0, 1.0}, 50));
  drive(target, 1, 2, 10);
  target = source;
  EXPECT_EQ(target.config().state_dims, 2u);
  EXPECT_EQ(target.to_bytes(), source.to_bytes());
  expect_same_trace(drive(source, 2, 9, 30), drive(target, 2, 9, 30));
  fido::ControlSystem& alias = target;
  target = alias;  // self-assignment keeps the learner
  EXPECT_EQ(target.to_bytes(), source.to_bytes());
}

TEST(ControlSystemCopy, CopyKeepsAPendingAction) {
  fido::ControlSystem original(small_config(3));
  drive(original, 2, 8, 20);
  original.choose_action({0.2, 0.2});
  fido::ControlSystem clone(original);
  original.reward(0.7, {0.3, 0.3});
  clone.reward(0.7, {0.3, 0.3});
  EXPECT_EQ(clone.to_bytes(), original.to_bytes());
}

TEST(ControlSystemMove, MovedLearnerContinues) {
  fido::ControlSystem original(small_config(3));
  fido::ControlSystem twin(small_config(3));
  drive(original, 2, 8, 30);
  drive(twin, 2, 8, 30);
  fido::ControlSystem moved(std::move(original));
  EXPECT_EQ(moved.to_bytes(), twin.to_bytes());
  expect_same_trace(drive(moved, 2, 9, 30), drive(twin, 2, 9, 30));

  fido::ControlSystem assigned(make_config(1, {0.0}, {1.0}));
  assigned = std::move(moved);
  EXPECT_EQ(assigned.config().state_dims, 2u);
  EXPECT_EQ(assigned.to_bytes(), twin.to_bytes());
  expect_same_trace(drive(assigned, 2, 10, 20), drive(twin, 2, 10, 20));
}

TEST(ControlSystemDeterminism, SameSeedSameRunDifferentSeedDifferentRun) {
  fido::ControlSystem a(small_config(42)), b(small_config(42)), c(small_config(43));
  const Trace ta = drive(a, 2, 1, 60), tb = drive(b, 2, 1, 60), tc = drive(c, 2, 1, 60);
  expect_same_trace(ta, tb);
  EXPECT_NE(ta.chosen, tc.chosen);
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
