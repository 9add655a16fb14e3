// KernelQLearner as a robot program uses it: config checks, learning a few tasks over many seeds,
// forgetting after a change, learn(), load_learner() and memory_bound(). The Learner contract and
// persistence are the typed suites' (learner_contract_test, persistence_test).
#include "fido/kernel_q_learner.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <limits>
#include <string>
#include <vector>

#include "fido/control_system.h"
#include "fido/discrete_q_learner.h"
#include "fido/errors.h"
#include "fido/model_file.h"
#include "fido/rng.h"
#include "support/temp_dir.h"

namespace {

using fido::KernelQLearner;
using fido::KernelQLearnerConfig;

KernelQLearnerConfig small_config(std::uint64_t seed = 1) {
  KernelQLearnerConfig c;
  c.state_dims = 1;
  c.action_min = {0.0};
  c.action_max = {1.0};
  c.seed = seed;
  return c;
}

void expect_rejected(const std::function<void(KernelQLearnerConfig&)>& change, const std::string& field) {
  KernelQLearnerConfig c = small_config();
  change(c);
  try {
    KernelQLearner l(c);
    ADD_FAILURE() << field << ": accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find(field), std::string::npos) << e.what();
  }
}

TEST(KernelQLearner, RejectsBadConfigsNamingTheField) {
  expect_rejected([](auto& c) { c.state_dims = 0; }, "state_dims");
  expect_rejected([](auto& c) { c.action_min = {}; c.action_max = {}; }, "action_min");
  expect_rejected([](auto& c) { c.action_max = {0.0}; }, "action_max");
  expect_rejected([](auto& c) { c.action_max = {1.0, 2.0}; }, "action_max");
  expect_rejected([](auto& c) { c.action_min = {NAN}; }, "action_min");
  expect_rejected([](auto& c) { c.action_min.assign(13, 0.0); c.action_max.assign(13, 1.0); }, "action_min");
  expect_rejected([](auto& c) { c.memory_capacity = 1; }, "memory_capacity");
  expect_rejected([](auto& c) { c.memory_capacity = 5000; }, "memory_capacity");
  expect_rejected([](auto& c) { c.discount = 1.0; }, "discount");
  expect_rejected([](auto& c) { c.targets_per_reward = 1000; }, "targets_per_reward");
  expect_rejected([](auto& c) { c.state_length_scales = {}; }, "state_length_scales");
  expect_rejected([](auto& c) { c.action_length_scales = {0.0}; }, "action_length_scales");
  expect_rejected([](auto& c) { c.linear_weights = {-1.0}; }, "linear_weights");
  expect_rejected([](auto& c) { c.noise_variances = {1e-9}; }, "noise_variances");
  expect_rejected([](auto& c) { c.state_degrees = {5}; }, "state_degrees");
  expect_rejected([](auto& c) { c.state_length_prior = 0; }, "state_length_prior");
  expect_rejected([](auto& c) { c.local_variance = -1; }, "local_variance");
  expect_rejected([](auto& c) {
    c.local_variance = 0;
    c.linear_weights = {0.0};
    c.shared_action_weights = {0.0};
  }, "local_variance");
  expect_rejected([](auto& c) { c.shared_action_weights = {-0.1}; }, "shared_action_weights[0]");
  expect_rejected([](auto& c) { c.shared_action_weights = {}; }, "shared_action_weights");
  expect_rejected([](auto& c) { c.local_variance_scales = {}; }, "local_variance_scales");
  expect_rejected([](auto& c) { c.local_variance_scales = {1.0, 0.0}; }, "local_variance_scales[1]");
  expect_rejected([](auto& c) { c.local_variance_scales = {std::nan("")}; }, "local_variance_scales[0]");
  expect_rejected([](auto& c) { c.local_variance_scales.assign(17, 1.0); }, "local_variance_scales");
  expect_rejected([](auto& c) { c.local_variance_prior_width = -0.5; }, "local_variance_prior_width");
  expect_rejected([](auto& c) { c.local_variance_prior_width = std::numeric_limits<double>::infinity(); },
                  "local_variance_prior_width");
  expect_rejected([](auto& c) { c.pure_action_weight = 2; }, "pure_action_weight");
  expect_rejected([](auto& c) { c.action_min.assign(3, 0.0); c.action_max.assign(3, 1.0); c.search_points = 7; },
                  "search_points");
  expect_rejected([](auto& c) { c.exploration = -1; }, "exploration");
  expect_rejected([](auto& c) { c.change_window = 128; }, "change_window");
  expect_rejected([](auto& c) { c.change_threshold = 0; }, "change_threshold");
  expect_rejected([](auto& c) { c.action_length_hold_points = 1025; }, "action_length_hold_points");
}

TEST(KernelQLearner, BadCallsThrowAndChangeNothing) {
  KernelQLearner l(small_config());
  EXPECT_THROW(l.reward(1.0, {0.5}), std::invalid_argument) << "no pending action";
  l.choose_action({0.2});
  const auto before = l.to_bytes();
  EXPECT_THROW(l.choose_action({0.1, 0.2}), std::invalid_argument);
  EXPECT_THROW(l.choose_action({NAN}), std::invalid_argument);
  EXPECT_THROW(l.reward(NAN, {0.5}), std::invalid_argument);
  EXPECT_THROW(l.reward(1e7, {0.5}), std::invalid_argument);
  EXPECT_THROW(l.reward(1.0, {INFINITY}), std::invalid_argument);
  EXPECT_THROW(l.learn({0.1}, {0.5, 0.5}, 1.0, {0.1}), std::invalid_argument);
  EXPECT_THROW(l.learn({0.1}, {NAN}, 1.0, {0.1}), std::invalid_argument);
  EXPECT_THROW(l.best_action({}), std::invalid_argument);
  EXPECT_EQ(l.to_bytes(), before);
}

TEST(KernelQLearner, HugeStatesAreClampedNotFatal) {
  KernelQLearner l(small_config());
  for (int i = 0; i < 40; ++i) {
    const double s = i % 2 == 0 ? 1e30 : -1e30;  // within float range: a float build refuses more
    const auto a = l.choose_action({s});
    ASSERT_TRUE(a[0] >= 0 && a[0] <= 1);
    l.reward(a[0] > 0.5 ? 1 : -1, {s});
  }
  EXPECT_TRUE(std::isfinite(l.best_action({1e30})[0]));
  EXPECT_NO_THROW(KernelQLearner::from_bytes(l.to_bytes()));
}

// A one-step task: in state s in [-1, 1] the best action is (s + 1) / 2; reward 1 - 4 |a - best|.
double follow_reward(double s, double a) { return 1 - 4 * std::abs(a - (s + 1) / 2); }

// Rewards until the greedy action is within 0.1 of the best at 9 test states, or 0 if not by 60.
int rewards_to_follow(KernelQLearner& l, fido::Rng& world) {
  for (int i = 1; i <= 60; ++i) {
    const double s = world.uniform(-1, 1);
    const auto a = l.choose_action({s});
    l.reward(follow_reward(s, a[0]), {world.uniform(-1, 1)});
    bool ok = true;
    for (int k = 0; k <= 8 && ok; ++k) {
      const double t = -1 + 0.25 * k;
      ok = std::abs(l.best_action({t})[0] - (t + 1) / 2) < 0.1;
    }
    if (ok) return i;
  }
  return 0;
}

TEST(KernelQLearner, LearnsAStateDependentActionOverManySeeds) {
  std::vector<int> rewards;
  for (std::uint64_t seed = 1; seed <= 20; ++seed) {
    KernelQLearner l(small_config(seed));
    fido::Rng world(100 + seed);
    rewards.push_back(rewards_to_follow(l, world));
  }
  int solved = 0;
  for (int r : rewards) solved += r > 0;
  std::sort(rewards.begin(), rewards.end(), [](int a, int b) { return (a == 0 ? 1000 : a) < (b == 0 ? 1000 : b); });
  // Measured over seeds 1-100: 92 solve within 60 rewards (93 at exploration 1, the old default),
  // and these 20 give 18, the tenth fastest after 18 rewards.
  EXPECT_GE(solved, 18);
  EXPECT_LE(rewards[9], 30) << "median rewards to learn";
}

TEST(KernelQLearner, LiveTrainingConfigSearchesTheLocalScale) {
  // The default searches it at either pace; live_training_config() also sets the grid of a config
  // that fixed it.
  EXPECT_EQ(KernelQLearnerConfig{}.local_variance_scales, (std::vector<double>{0.1, 0.3, 1.0, 3.0}));
  KernelQLearnerConfig lockstep = small_config(3);
  lockstep.local_variance_scales = {1.0};
  const KernelQLearnerConfig live = live_training_config(lockstep);
  EXPECT_EQ(live.local_variance_scales, (std::vector<double>{0.1, 0.3, 1.0, 3.0}));
  EXPECT_EQ(live.shared_action_weights, lockstep.shared_action_weights);
  EXPECT_EQ(live.seed, lockstep.seed);
  EXPECT_NO_THROW(live.validate());
}

TEST(KernelQLearner, RelearnsAfterTheTaskChangesWithForgetting) {
  // Learn "best = (s + 1) / 2", then the task flips to "best = (1 - s) / 2". With the change
  // detector the median relearning is faster than without, and not much slower than fresh.
  auto relearn = [](std::size_t window) {
    std::vector<int> counts;
    for (std::uint64_t seed = 1; seed <= 9; ++seed) {
      KernelQLearnerConfig c = small_config(seed);
      c.change_window = window;
      c.memory_capacity = 64;
      KernelQLearner l(c);
      fido::Rng world(200 + seed);
      for (int i = 0; i < 60; ++i) {
        const double s = world.uniform(-1, 1);
        l.reward(follow_reward(s, l.choose_action({s})[0]), {world.uniform(-1, 1)});
      }
      int count = 0;
      for (int i = 1; i <= 80 && count == 0; ++i) {
        const double s = world.uniform(-1, 1);
        l.reward(follow_reward(-s, l.choose_action({s})[0]), {world.uniform(-1, 1)});
        bool ok = true;
        for (int k = 0; k <= 8 && ok; ++k) {
          const double t = -1 + 0.25 * k;
          ok = std::abs(l.best_action({t})[0] - (1 - t) / 2) < 0.1;
        }
        if (ok) count = i;
      }
      counts.push_back(count == 0 ? 1000 : count);
    }
    std::sort(counts.begin(), counts.end());
    return counts[counts.size() / 2];
  };
  const int with = relearn(4), without = relearn(0);
  std::printf("median rewards to relearn: forgetting on %d, off %d\n", with, without);
  EXPECT_LT(with, without) << "forgetting on: " << with << ", off: " << without;
  EXPECT_LE(with, 40);
}

TEST(KernelQLearner, LearnTakesAnObservedExperienceAndKeepsThePendingAction) {
  KernelQLearner a(small_config()), b(small_config());
  const auto chosen = a.choose_action({0.3});
  a.learn({0.3}, {0.9}, 1.0, {0.3});
  EXPECT_EQ(a.stats().rewards, 1u);
  EXPECT_EQ(a.stats().replay_size, 1u);
  EXPECT_NO_THROW(a.reward(0.5, {0.3})) << "the pending action survives learn()";
  b.learn({0.3}, {5.0}, 1.0, {0.3});  // out of the box: clamped to 1
  EXPECT_NEAR(b.best_action({0.3})[0], 1.0, 0.05);
  (void)chosen;
}

TEST(KernelQLearner, LearnCreditedOfOneTransitionIsLearn) {
  // A group of one: noise scale 1, no E-step; without the change detector the same learning.
  KernelQLearnerConfig c = small_config(3);
  c.change_window = 0;
  KernelQLearner a(c), b(c);
  fido::Rng world(8);
  for (int i = 0; i < 40; ++i) {
    const std::vector<double> s = {world.uniform(-1, 1)}, u = {world.uniform(0, 1)}, next = {world.uniform(-1, 1)};
    const double r = world.uniform(-1, 1);
    a.learn(s, u, r, next);
    const fido::CreditedTransition t{s, u, next, 0.37};
    b.learn_credited(std::span(&t, 1), r);
  }
  for (double s : {-0.8, 0.1, 0.6}) {
    for (double u : {0.0, 0.4, 0.9}) {
      EXPECT_EQ(a.predict({s}, {u}).mean, b.predict({s}, {u}).mean);
      EXPECT_EQ(a.predict({s}, {u}).sd, b.predict({s}, {u}).sd);
    }
    EXPECT_EQ(a.best_action({s}), b.best_action({s}));
  }
  EXPECT_EQ(a.stats().rewards, b.stats().rewards);
}

// The immediate reward of the credit test: state-independent, best at action 0.8.
double credit_truth(double u) { return 1 - 4 * (u - 0.8) * (u - 0.8); }

// The root-mean-square error of the learner's Q against credit_truth (discount 0: Q is the
// immediate reward) over a grid of states and actions.
double credit_error(const KernelQLearner& l) {
  double sum = 0;
  int count = 0;
  for (double s = -0.9; s <= 0.9; s += 0.3) {
    for (double u = 0.0; u <= 1.0; u += 0.1) {
      const double e = l.predict({s}, {u}).mean - credit_truth(u);
      sum += e * e;
      ++count;
    }
  }
  return std::sqrt(sum / count);
}

TEST(KernelQLearner, LearnCreditedFindsWhichTransitionARewardRatesOverManySeeds) {
  // Each late reward rates one of three transitions of equal delay weight. Learning it as a
  // mixture (learn_credited) against every transition learning the whole reward (learn() each, the
  // credit rule `full`), after 10 rewards of one transition each. Measured over seeds 1-12: the
  // mixture's error is below full's on every seed, 0.04-0.50 of it (median 0.08).
  int better = 0;
  std::vector<double> ratios;
  for (std::uint64_t seed = 1; seed <= 12; ++seed) {
    KernelQLearnerConfig c = small_config(seed);
    c.discount = 0;
    KernelQLearner mixture(c), full(c);
    fido::Rng world(500 + seed);
    for (int i = 0; i < 10; ++i) {
      const std::vector<double> s = {world.uniform(-1, 1)}, u = {world.uniform(0, 1)};
      mixture.learn(s, u, credit_truth(u[0]), s);
      full.learn(s, u, credit_truth(u[0]), s);
    }
    for (int g = 0; g < 25; ++g) {
      std::vector<std::vector<double>> states, actions;
      for (int j = 0; j < 3; ++j) {
        states.push_back({world.uniform(-1, 1)});
        actions.push_back({world.uniform(0, 1)});
      }
      const auto rated = static_cast<std::size_t>(world.uniform(0, 3));
      const double r = credit_truth(actions[std::min<std::size_t>(rated, 2)][0]);
      std::vector<fido::CreditedTransition> group;
      for (std::size_t j = 0; j < 3; ++j) {
        group.push_back({states[j], actions[j], states[j], 1.0});
        full.learn(states[j], actions[j], r, states[j]);
      }
      mixture.learn_credited(group, r);
    }
    const double ratio = credit_error(mixture) / credit_error(full);
    ratios.push_back(ratio);
    better += ratio < 1;
  }
  std::sort(ratios.begin(), ratios.end());
  EXPECT_GE(better, 11) << "seeds where the mixture learns the response better";
  EXPECT_LT(ratios[6], 0.3) << "median error ratio, mixture / full";
}

TEST(KernelQLearner, LearnCreditedRejectsBadGroupsAndChangesNothing) {
  KernelQLearner l(small_config());
  l.learn({0.1}, {0.5}, 0.5, {0.2});
  const auto before = l.to_bytes();
  const std::vector<double> s = {0.1}, u = {0.5}, wide = {0.5, 0.5}, bad = {NAN};
  const fido::CreditedTransition good{s, u, s, 0.5};
  const auto rejects = [&](std::vector<fido::CreditedTransition> group, double r, double noise, const char* why) {
    EXPECT_THROW(l.learn_credited(group, r, noise), std::invalid_argument) << why;
  };
  rejects({}, 1.0, 0.2, "an empty group");
  rejects(std::vector<fido::CreditedTransition>(fido::kKernelMaxCreditGroup + 1, good), 1.0, 0.2, "too many");
  rejects({good, {s, u, s, 0.0}}, 1.0, 0.2, "a weight of 0");
  rejects({good, {s, u, s, -0.5}}, 1.0, 0.2, "a negative weight");
  rejects({good, {s, u, s, NAN}}, 1.0, 0.2, "a NaN weight");
  rejects({good, {s, u, s, INFINITY}}, 1.0, 0.2, "an infinite weight");
  rejects({good, {s, wide, s, 0.5}}, 1.0, 0.2, "a second member's action of the wrong size");
  rejects({good, {s, bad, s, 0.5}}, 1.0, 0.2, "a NaN action");
  rejects({good, {bad, u, s, 0.5}}, 1.0, 0.2, "a NaN state");
  rejects({good, {s, u, wide, 0.5}}, 1.0, 0.2, "a next state of the wrong size");
  rejects({good}, NAN, 0.2, "a NaN reward");
  rejects({good}, 1e7, 0.2, "a reward too large");
  rejects({good}, 1.0, 0.0, "reward noise 0");
  rejects({good}, 1.0, NAN, "NaN reward noise");
  EXPECT_EQ(l.to_bytes(), before);
  EXPECT_NO_THROW(l.learn_credited(std::vector<fido::CreditedTransition>(fido::kKernelMaxCreditGroup, good), 1.0));
  EXPECT_EQ(l.stats().rewards, 1 + fido::kKernelMaxCreditGroup);
}

TEST(KernelQLearner, PredictGivesTheModelsQAndChangesNothing) {
  KernelQLearner l(small_config());
  const auto fresh = l.predict({0.3}, {0.9});
  EXPECT_EQ(fresh.mean, 0.0) << "the prior mean is zero";
  EXPECT_GT(fresh.sd, 0.0);
  for (int i = 0; i < 5; ++i) l.learn({0.3}, {0.9}, 1.0, {0.3});
  const std::vector<std::uint8_t> before = l.to_bytes();
  const auto learned = l.predict({0.3}, {0.9});
  // Five rewards of 1 with discount 0.7: the fitted-Q target is above 1, the mean near it.
  EXPECT_GT(learned.mean, 0.8);
  EXPECT_LT(learned.sd, fresh.sd) << "five samples there make it surer";
  EXPECT_LT(l.predict({0.3}, {0.0}).mean, learned.mean) << "far from the samples the mean is lower";
  EXPECT_EQ(l.predict({0.3}, {5.0}).mean, l.predict({0.3}, {1.0}).mean) << "the action is clamped";
  EXPECT_THROW(l.predict({0.3, 0.1}, {0.9}), std::invalid_argument);
  EXPECT_THROW(l.predict({0.3}, {0.9, 0.1}), std::invalid_argument);
  EXPECT_THROW(l.predict({std::nan("")}, {0.9}), std::invalid_argument);
  EXPECT_THROW(l.predict({0.3}, {INFINITY}), std::invalid_argument);
  EXPECT_EQ(l.to_bytes(), before);
}

// Stay-still's first rewards: every corner of the box punished. Flat data say nothing about how
// fast Q varies over the action; held, the action length-scale stays short, so the untried centre
// keeps more of its prior value than when the search is free to take the longest (which a flat
// response fits best) and spread the corners' -1s over the middle.
TEST(KernelQLearner, HoldingTheActionLengthScaleKeepsFlatPunishmentsFromSpreading) {
  int centre_higher = 0;
  constexpr int kSeeds = 12;
  for (std::uint64_t seed = 1; seed <= kSeeds; ++seed) {
    KernelQLearnerConfig held;
    held.state_dims = 2;
    held.action_min = {-1.0, -1.0};
    held.action_max = {1.0, 1.0};
    held.seed = seed;
    KernelQLearnerConfig free = held;
    free.action_length_hold_points = 0;
    KernelQLearner a(held), b(free);
    fido::Rng rng(seed);
    for (int i = 0; i < 24; ++i) {
      const std::vector<double> s = {rng.uniform(-1, 1), rng.uniform(-1, 1)};
      const std::vector<double> u = {rng.uniform() < 0.5 ? -1.0 : 1.0, rng.uniform() < 0.5 ? -1.0 : 1.0};
      const std::vector<double> next = {rng.uniform(-1, 1), rng.uniform(-1, 1)};
      a.learn(s, u, -1.0, next);
      b.learn(s, u, -1.0, next);
    }
    const std::vector<double> s = {0.0, 0.0}, centre = {0.0, 0.0};
    if (a.predict(s, centre).mean > b.predict(s, centre).mean + 1e-3) ++centre_higher;
  }
  EXPECT_GE(centre_higher, 10) << centre_higher << " of " << kSeeds << " seeds";
}

TEST(KernelQLearner, StatsAndUncertainty) {
  KernelQLearner l(small_config());
  EXPECT_EQ(l.uncertainty(), 1.0);
  double first = 0;
  for (int i = 0; i < 30; ++i) {
    const double a = l.choose_action({0.5})[0];
    if (i == 0) first = l.uncertainty();
    l.reward(1 - std::abs(a - 0.5), {0.5});
  }
  l.choose_action({0.5});
  EXPECT_LT(l.uncertainty(), first) << "thirty samples of one state make it surer there";
  EXPECT_GE(l.uncertainty(), 0.0);
  EXPECT_EQ(l.stats().uncertainty, l.uncertainty());
  EXPECT_EQ(l.stats().replay_size, 30u);
  EXPECT_EQ(l.stats().hidden_neurons, 0u);
}

TEST(LoadLearner, OpensEveryKindByWhatItsFileSays) {
  fido::testing::TempDir dir;
  KernelQLearner kernel(small_config());
  kernel.choose_action({0.1});
  kernel.reward(1.0, {0.2});
  fido::ControlSystemConfig cc;
  cc.state_dims = 1;
  cc.action_min = {0.0};
  cc.action_max = {1.0};
  fido::ControlSystem fido_learner(cc);
  fido::DiscreteQLearnerConfig dc;
  dc.state_dims = 1;
  dc.actions = {{0.0}, {1.0}};
  fido::DiscreteQLearner discrete(dc);
  kernel.save(dir.path() / "k.fido");
  fido_learner.save(dir.path() / "c.fido");
  discrete.save(dir.path() / "d.fido");

  auto k = fido::load_learner(dir.path() / "k.fido");
  ASSERT_NE(dynamic_cast<KernelQLearner*>(k.get()), nullptr);
  EXPECT_EQ(k->stats().rewards, 1u);
  EXPECT_EQ(k->best_action({0.3}), kernel.best_action({0.3}));
  EXPECT_NE(dynamic_cast<fido::ControlSystem*>(fido::load_learner(dir.path() / "c.fido").get()), nullptr);
  EXPECT_NE(dynamic_cast<fido::DiscreteQLearner*>(fido::load_learner(dir.path() / "d.fido").get()), nullptr);
  EXPECT_NE(dynamic_cast<KernelQLearner*>(fido::learner_from_bytes(kernel.to_bytes()).get()), nullptr);

  auto bytes = kernel.to_bytes();
  bytes[12] = 9;  // the kind
  try {
    fido::learner_from_bytes(bytes, "robot.fido");
    ADD_FAILURE() << "an unknown kind loaded";
  } catch (const fido::ModelError& e) {
    EXPECT_NE(std::string(e.what()).find("robot.fido"), std::string::npos) << e.what();
  }
  EXPECT_THROW(fido::load_learner(dir.path() / "missing.fido"), fido::ModelError);
}

TEST(KernelQLearner, MemoryBoundGrowsWithTheMemory) {
  KernelQLearnerConfig c = small_config();
  c.memory_capacity = 64;
  const std::size_t small = fido::memory_bound(c);
  c.memory_capacity = 256;
  const std::size_t large = fido::memory_bound(c);
  // Three capacity^2 matrices dominate: 4x the points, about 16x the bytes.
  EXPECT_GT(large, 10 * small);
  EXPECT_GT(small, 3 * 64 * 64 * sizeof(double));
  c.memory_capacity = 0;
  EXPECT_THROW(fido::memory_bound(c), std::invalid_argument);
}

}  // namespace
