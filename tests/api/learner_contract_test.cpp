// The Learner contract (include/fido/learner.h), once, for every learner (support/learners.h):
// calling conventions, valid actions, bad calls that throw std::invalid_argument and change
// nothing, stats(), reset(), copy and move, determinism. What only one learner has (the action
// box, the discrete action set, learn(), the architecture search, each config's rules) is tested
// in that learner's own file.
#include <gtest/gtest.h>

#include <algorithm>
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
#include "support/drive.h"
#include "support/learners.h"
#include "support/run_isolated.h"

namespace {

using fido::testing::bits;
using fido::testing::drive;
using fido::testing::expect_same_trace;
using fido::testing::kStateDims;
using fido::testing::LearnerTraits;
using fido::testing::random_state;
using fido::testing::Trace;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

template <class L>
L make(std::uint64_t seed = 7) {
  return L(LearnerTraits<L>::config(seed));
}

template <class L>
class LearnerContract : public ::testing::Test {
 protected:
  // A learner with some history, for the bad-call tests.
  void SetUp() override { drive(learner_, kStateDims, 11, 30); }

  // Runs `call`, which must throw std::invalid_argument, and checks that nothing changed.
  template <class F>
  void expect_rejected(F call, const std::string& what) {
    const std::vector<std::uint8_t> before = learner_.to_bytes();
    EXPECT_THROW(call(), std::invalid_argument) << what;
    EXPECT_EQ(learner_.to_bytes(), before) << what << " changed the learner";
  }

  L learner_ = make<L>();
};

TYPED_TEST_SUITE(LearnerContract, fido::testing::AllLearners, fido::testing::LearnerNames);

// ------------------------------------------------------------------------------------------------
// Calling conventions

TYPED_TEST(LearnerContract, VectorSpanAndBracedListGiveTheSameActions) {
  TypeParam by_vector = make<TypeParam>(), by_list = make<TypeParam>(), by_span = make<TypeParam>();
  const std::vector<double> s = {0.5, 0.2}, next = {-0.1, 0.3};
  for (int i = 0; i < 10; ++i) {
    const std::vector<double> a = by_vector.choose_action(s);
    EXPECT_EQ(bits(a), bits(by_list.choose_action({0.5, 0.2})));
    EXPECT_EQ(bits(a), bits(by_span.choose_action(std::span<const double>(s))));
    EXPECT_EQ(bits(by_vector.best_action(s)), bits(by_list.best_action({0.5, 0.2})));
    by_vector.reward(0.25, next);
    by_list.reward(0.25, {-0.1, 0.3});
    by_span.reward(0.25, std::span<const double>(next));
  }
  EXPECT_EQ(by_vector.stats().rewards, 10u);
  EXPECT_EQ(by_vector.to_bytes(), by_list.to_bytes());
  EXPECT_EQ(by_vector.to_bytes(), by_span.to_bytes());
}

TYPED_TEST(LearnerContract, WorksThroughALearnerReference) {
  TypeParam direct = make<TypeParam>(), behind = make<TypeParam>();
  fido::Learner& learner = behind;
  for (int i = 0; i < 10; ++i) {
    EXPECT_EQ(bits(learner.choose_action({0.5, 0.2})), bits(direct.choose_action({0.5, 0.2})));
    EXPECT_EQ(bits(learner.best_action({0.5, 0.2})), bits(direct.best_action({0.5, 0.2})));
    learner.reward(-0.5, {0.1, 0.1});
    direct.reward(-0.5, {0.1, 0.1});
  }
  const std::vector<double> v = {0.0, -0.7};
  EXPECT_EQ(bits(learner.choose_action(v)), bits(direct.choose_action(v)));
  learner.reward(1.0, v);
  direct.reward(1.0, v);
  EXPECT_EQ(learner.stats().rewards, 11u);
  EXPECT_EQ(behind.to_bytes(), direct.to_bytes());
}

TYPED_TEST(LearnerContract, BestActionChangesNothing) {
  TypeParam& l = this->learner_;
  const auto before = l.to_bytes();
  const auto first = l.best_action({0.3, -0.3});
  for (int i = 0; i < 5; ++i) EXPECT_EQ(bits(l.best_action({0.3, -0.3})), bits(first));
  EXPECT_EQ(l.to_bytes(), before);
}

// Inside the box (ControlSystem) or one of the actions (DiscreteQLearner), for states far outside
// the usual range too, while the learner learns.
TYPED_TEST(LearnerContract, EveryActionIsValid) {
  for (std::uint64_t seed : {1u, 2u}) {
    TypeParam l = make<TypeParam>(seed);
    fido::Rng world(100 + seed);
    std::vector<double> state = random_state(world, kStateDims);
    for (int i = 0; i < 150; ++i) {
      ASSERT_TRUE(LearnerTraits<TypeParam>::valid_action(l, l.choose_action(state))) << "step " << i;
      ASSERT_TRUE(LearnerTraits<TypeParam>::valid_action(l, l.best_action(state))) << "step " << i;
      const std::vector<double> far = {world.uniform(-50, 50), world.uniform(-1e3, 1e3)};
      ASSERT_TRUE(LearnerTraits<TypeParam>::valid_action(l, l.best_action(far))) << "step " << i;
      const double r = world.uniform(-1.0, 1.0);
      state = random_state(world, kStateDims);
      l.reward(r, state);
    }
  }
}

// ------------------------------------------------------------------------------------------------
// Bad calls throw std::invalid_argument and change nothing

TYPED_TEST(LearnerContract, WrongStateDimension) {
  TypeParam& l = this->learner_;
  const std::vector<double> none, one = {0.1}, three = {0.1, 0.2, 0.3};
  this->expect_rejected([&] { l.choose_action(none); }, "choose_action({})");
  this->expect_rejected([&] { l.choose_action(one); }, "choose_action(1 value)");
  this->expect_rejected([&] { l.choose_action(three); }, "choose_action(3 values)");
  this->expect_rejected([&] { l.choose_action({0.1, 0.2, 0.3}); }, "choose_action braced 3 values");
  this->expect_rejected([&] { (void)l.best_action(one); }, "best_action(1 value)");
  this->expect_rejected([&] { (void)l.best_action(three); }, "best_action(3 values)");
  l.choose_action({0.0, 0.0});
  this->expect_rejected([&] { l.reward(0.5, one); }, "reward(new_state of 1 value)");
  this->expect_rejected([&] { l.reward(0.5, three); }, "reward(new_state of 3 values)");
  this->expect_rejected([&] { l.reward(0.5, none); }, "reward(empty new_state)");
}

TYPED_TEST(LearnerContract, NonFiniteState) {
  TypeParam& l = this->learner_;
  for (double bad : {kNaN, kInf, -kInf}) {
    for (std::size_t i = 0; i < kStateDims; ++i) {
      std::vector<double> s = {0.1, 0.2};
      s[i] = bad;
      this->expect_rejected([&] { l.choose_action(s); }, "choose_action(non-finite)");
      this->expect_rejected([&] { (void)l.best_action(s); }, "best_action(non-finite)");
    }
  }
}

// Regression: in a float build a finite double above FLT_MAX used to become inf in the cast to
// the internal scalar. It must be refused there, and stay legal where the scalar is double.
TYPED_TEST(LearnerContract, StateBeyondTheScalarRange) {
  TypeParam& l = this->learner_;
  const double huge = std::nextafter(static_cast<double>(std::numeric_limits<float>::max()), kInf);
  for (double v : {huge, -huge, 1e300}) {
    if constexpr (std::is_same_v<fido::Scalar, float>) {
      this->expect_rejected([&] { l.choose_action({v, 0.0}); }, "choose_action(beyond FLT_MAX)");
      this->expect_rejected([&] { (void)l.best_action({0.0, v}); }, "best_action(beyond FLT_MAX)");
      l.choose_action({0.4, 0.4});
      this->expect_rejected([&] { l.reward(0.5, {v, 0.0}); }, "reward(new_state beyond FLT_MAX)");
      l.reward(0.5, {0.0, 0.0});
    } else {
      EXPECT_NO_THROW(l.choose_action({v, 0.0}));
      EXPECT_NO_THROW(l.reward(0.5, {0.0, 0.0}));
    }
  }
  const double largest = static_cast<double>(std::numeric_limits<float>::max());
  EXPECT_NO_THROW(l.choose_action({largest, -largest}));
  EXPECT_NO_THROW(l.reward(0.5, {0.0, 0.0}));
}

TYPED_TEST(LearnerContract, NonFiniteRewardOrNewStateKeepsThePendingAction) {
  TypeParam& l = this->learner_;
  l.choose_action({0.4, 0.4});
  for (double bad : {kNaN, kInf, -kInf}) {
    this->expect_rejected([&] { l.reward(bad, {0.0, 0.0}); }, "reward(non-finite reward)");
    this->expect_rejected([&] { l.reward(0.5, {bad, 0.0}); }, "reward(non-finite new_state[0])");
    this->expect_rejected([&] { l.reward(0.5, {0.0, bad}); }, "reward(non-finite new_state[1])");
  }
  // The pending action survived the rejected calls and is still rewarded normally.
  TypeParam twin = make<TypeParam>();
  drive(twin, kStateDims, 11, 30);
  twin.choose_action({0.4, 0.4});
  l.reward(0.5, {0.0, 0.0});
  twin.reward(0.5, {0.0, 0.0});
  EXPECT_EQ(l.to_bytes(), twin.to_bytes());
  EXPECT_EQ(l.stats().rewards, 31u);
}

TYPED_TEST(LearnerContract, RewardBeyondTheLimit) {
  TypeParam& l = this->learner_;
  l.choose_action({0.4, 0.4});
  const double over = std::nextafter(fido::kMaxRewardMagnitude, kInf);
  this->expect_rejected([&] { l.reward(over, {0.0, 0.0}); }, "reward just above the limit");
  this->expect_rejected([&] { l.reward(-over, {0.0, 0.0}); }, "reward just below -limit");
  this->expect_rejected([&] { l.reward(1e300, {0.0, 0.0}); }, "reward 1e300");
  EXPECT_NO_THROW(l.reward(-fido::kMaxRewardMagnitude, {0.0, 0.0}));
}

TYPED_TEST(LearnerContract, RewardWithoutPendingAction) {
  TypeParam& l = this->learner_;  // after the fixture's last reward nothing is pending
  this->expect_rejected([&] { l.reward(0.5, {0.0, 0.0}); }, "reward() after the pending one was consumed");
  l.choose_action({0.0, 0.0});
  l.reward(0.5, {0.0, 0.0});
  this->expect_rejected([&] { l.reward(0.5, {0.0, 0.0}); }, "second reward()");
}

TYPED_TEST(LearnerContract, AFreshLearnerRejectsBadCallsToo) {
  TypeParam l = make<TypeParam>();
  const auto before = l.to_bytes();
  EXPECT_THROW(l.reward(0.5, {0.0, 0.0}), std::invalid_argument);
  EXPECT_THROW(l.choose_action({kNaN, 0.0}), std::invalid_argument);
  EXPECT_THROW(l.choose_action({0.0}), std::invalid_argument);
  EXPECT_EQ(l.to_bytes(), before);
  EXPECT_EQ(l.stats().rewards, 0u);
}

// Rewards at the limit are legal, and must not overflow the model into NaN or infinity (which
// would also make to_bytes() write a model that from_bytes() refuses).
TYPED_TEST(LearnerContract, RewardsAtTheLimitKeepTheModelFiniteAndLoadable) {
  TypeParam l = make<TypeParam>();
  for (int i = 0; i < 40; ++i) {
    l.choose_action({0.1 * (i % 7), 0.2});
    l.reward(i % 2 == 0 ? fido::kMaxRewardMagnitude : -fido::kMaxRewardMagnitude, {0.2, 0.1});
  }
  EXPECT_TRUE(std::isfinite(l.stats().uncertainty)) << l.stats().uncertainty;
  EXPECT_NO_THROW(TypeParam::from_bytes(l.to_bytes()));
}

#if defined(FIDO_TEST_CAN_FORK)
// Rewards beyond the limit are refused; a learner fed them (and then normal ones) must neither
// hang nor end up with NaN inside it, with or without replay. Each run is in a child process, so
// that a hang fails the test instead of the run.
TYPED_TEST(LearnerContract, HugeRewardsNeitherHangNorPoisonTheLearner) {
  for (bool replay : {true, false}) {
    const std::string problem = fido::testing::run_isolated(
        [replay]() -> std::string {
          auto c = LearnerTraits<TypeParam>::config(5);
          LearnerTraits<TypeParam>::set_replay(c, replay);
          TypeParam l(c);
          for (int i = 0; i < 12; ++i) {
            l.choose_action({0.1, 0.2});
            try {
              l.reward(i % 2 == 1 ? -1e200 : 1e200, {0.2, 0.1});
            } catch (const std::invalid_argument&) {
              l.reward(0.0, {0.2, 0.1});  // rejected, still pending: reward it normally
            }
          }
          const fido::LearnerStats s = l.stats();
          if (!std::isfinite(s.uncertainty)) return "uncertainty = " + std::to_string(s.uncertainty);
          if (!(std::isfinite(s.temperature) && s.temperature > 0)) {
            return "temperature = " + std::to_string(s.temperature);
          }
          for (int i = 0; i < 20; ++i) {
            if (!LearnerTraits<TypeParam>::valid_action(l, l.choose_action({0.1 * i, 0.2}))) {
              return "an invalid action at step " + std::to_string(i);
            }
            l.reward(0.5, {0.0, 0.0});
          }
          try {
            TypeParam::from_bytes(l.to_bytes());
          } catch (const std::exception& e) {
            return std::string("its own model does not load: ") + e.what();
          }
          return "";
        },
        20);
    EXPECT_EQ(problem, "") << (replay ? "with" : "without") << " experience replay";
  }
}
#endif

// ------------------------------------------------------------------------------------------------
// stats()

TYPED_TEST(LearnerContract, AFreshLearnerHasNoHistory) {
  const TypeParam l = make<TypeParam>();
  const fido::LearnerStats s = l.stats();
  EXPECT_EQ(s.rewards, 0u);
  EXPECT_EQ(s.replay_size, 0u);
  EXPECT_EQ(s.architecture_changes, 0u);
  EXPECT_GT(s.temperature, 0.0);
  if (LearnerTraits<TypeParam>::kHasNetwork) {
    EXPECT_GT(s.hidden_neurons, 0u);
  }
  EXPECT_TRUE(std::isfinite(s.uncertainty) && s.uncertainty >= 0.0) << s.uncertainty;
}

TYPED_TEST(LearnerContract, CountsRewardsAndFillsReplayToCapacity) {
  auto c = LearnerTraits<TypeParam>::config(7);
  LearnerTraits<TypeParam>::set_memory(c, 16);
  TypeParam l(c);
  fido::Rng world(9);
  for (std::size_t i = 1; i <= 60; ++i) {
    l.choose_action(random_state(world, kStateDims));
    l.reward(world.uniform(-1, 1), random_state(world, kStateDims));
    const fido::LearnerStats s = l.stats();
    ASSERT_EQ(s.rewards, i);
    ASSERT_EQ(s.replay_size, std::min<std::size_t>(i, 16));
    ASSERT_GT(s.temperature, 0.0);
    if (LearnerTraits<TypeParam>::kHasNetwork) {
      ASSERT_GT(s.hidden_neurons, 0u);
    }
    ASSERT_TRUE(std::isfinite(s.uncertainty) && s.uncertainty >= 0.0) << s.uncertainty;
  }
  // A rejected reward() is not counted.
  EXPECT_THROW(l.reward(0.0, {0.0, 0.0}), std::invalid_argument);
  EXPECT_EQ(l.stats().rewards, 60u);
}

// ------------------------------------------------------------------------------------------------
// reset(), copy, move, determinism

TYPED_TEST(LearnerContract, ResetBehavesAsNewlyConstructed) {
  TypeParam trained = make<TypeParam>(13);
  drive(trained, kStateDims, 77, 120);
  trained.choose_action({0.1, 0.1});  // leave an action pending: reset() forgets it too
  trained.reset();
  TypeParam fresh = make<TypeParam>(13);
  EXPECT_EQ(trained.stats().rewards, 0u);
  EXPECT_EQ(trained.stats().replay_size, 0u);
  EXPECT_EQ(trained.stats().hidden_neurons, fresh.stats().hidden_neurons);
  EXPECT_THROW(trained.reward(0.0, {0.0, 0.0}), std::invalid_argument);
  EXPECT_EQ(trained.to_bytes(), fresh.to_bytes());
  EXPECT_EQ(trained.config().seed, 13u);
  expect_same_trace(drive(trained, kStateDims, 5, 80), drive(fresh, kStateDims, 5, 80));
}

TYPED_TEST(LearnerContract, ACloneContinuesIdentically) {
  TypeParam original = make<TypeParam>(3);
  drive(original, kStateDims, 8, 70);
  TypeParam clone(original);
  EXPECT_EQ(clone.to_bytes(), original.to_bytes());
  expect_same_trace(drive(original, kStateDims, 9, 60), drive(clone, kStateDims, 9, 60));
}

TYPED_TEST(LearnerContract, ACloneIsIndependent) {
  TypeParam original = make<TypeParam>(3);
  TypeParam twin = make<TypeParam>(3);  // never copied: what `original` must stay equal to
  drive(original, kStateDims, 8, 40);
  drive(twin, kStateDims, 8, 40);
  {
    TypeParam clone(original);
    drive(clone, kStateDims, 12345, 60);  // a different world
    clone.reset();
  }
  EXPECT_EQ(original.to_bytes(), twin.to_bytes());
  expect_same_trace(drive(original, kStateDims, 9, 30), drive(twin, kStateDims, 9, 30));
}

TYPED_TEST(LearnerContract, CopyAssignmentClones) {
  TypeParam source = make<TypeParam>(3);
  drive(source, kStateDims, 8, 40);
  auto other = LearnerTraits<TypeParam>::config(50);
  other.state_dims = 1;
  TypeParam target(other);
  drive(target, 1, 2, 10);
  target = source;
  EXPECT_EQ(target.config().state_dims, kStateDims);
  EXPECT_EQ(target.to_bytes(), source.to_bytes());
  expect_same_trace(drive(source, kStateDims, 9, 30), drive(target, kStateDims, 9, 30));
  TypeParam& alias = target;
  target = alias;  // self-assignment keeps the learner
  EXPECT_EQ(target.to_bytes(), source.to_bytes());
}

TYPED_TEST(LearnerContract, ACopyKeepsAPendingAction) {
  TypeParam original = make<TypeParam>(3);
  drive(original, kStateDims, 8, 20);
  original.choose_action({0.2, 0.2});
  TypeParam clone(original);
  original.reward(0.7, {0.3, 0.3});
  clone.reward(0.7, {0.3, 0.3});
  EXPECT_EQ(clone.to_bytes(), original.to_bytes());
}

TYPED_TEST(LearnerContract, AMovedLearnerContinues) {
  TypeParam original = make<TypeParam>(3), twin = make<TypeParam>(3);
  drive(original, kStateDims, 8, 30);
  drive(twin, kStateDims, 8, 30);
  TypeParam moved(std::move(original));
  EXPECT_EQ(moved.to_bytes(), twin.to_bytes());
  expect_same_trace(drive(moved, kStateDims, 9, 30), drive(twin, kStateDims, 9, 30));
  auto other = LearnerTraits<TypeParam>::config(1);
  other.state_dims = 1;
  TypeParam assigned(other);
  assigned = std::move(moved);
  EXPECT_EQ(assigned.config().state_dims, kStateDims);
  EXPECT_EQ(assigned.to_bytes(), twin.to_bytes());
  expect_same_trace(drive(assigned, kStateDims, 10, 20), drive(twin, kStateDims, 10, 20));
}

TYPED_TEST(LearnerContract, SameSeedSameRunDifferentSeedDifferentRun) {
  TypeParam a = make<TypeParam>(42), b = make<TypeParam>(42), c = make<TypeParam>(43);
  const Trace ta = drive(a, kStateDims, 1, 60), tb = drive(b, kStateDims, 1, 60),
              tc = drive(c, kStateDims, 1, 60);
  expect_same_trace(ta, tb);
  EXPECT_NE(ta.chosen, tc.chosen);
}

}  // namespace
