// ReplayMemory: ring order, capacity, the age-sampling law and restore() checks.
#include "rl/replay_memory.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "fido/rng.h"

namespace fido::rl {
namespace {

// Experience number `n` carries n in every field, so any slot can be traced back to its push.
void push_numbered(ReplayMemory& memory, int n) {
  const double x = n;
  Vector state(2), action(1), next_state(2);
  state << x, x + 0.25;
  action << -x;
  next_state << x + 0.5, x + 0.75;
  memory.push(state, action, static_cast<Scalar>(10 * x), next_state);
}

void expect_numbered(const ExperienceView& e, int n) {
  const double x = n;
  EXPECT_EQ(e.state[0], x);
  EXPECT_EQ(e.state[1], x + 0.25);
  EXPECT_EQ(e.action[0], -x);
  EXPECT_EQ(e.reward, 10 * x);
  EXPECT_EQ(e.next_state[0], x + 0.5);
  EXPECT_EQ(e.next_state[1], x + 0.75);
}

TEST(ReplayMemory, StartsEmptyWithItsCapacity) {
  const ReplayMemory memory(5, 2, 1);
  EXPECT_TRUE(memory.empty());
  EXPECT_EQ(memory.size(), 0u);
  EXPECT_EQ(memory.capacity(), 5u);
  EXPECT_EQ(memory.states().rows(), 2);
  EXPECT_EQ(memory.actions().rows(), 1);
  EXPECT_EQ(memory.next_states().cols(), 5);
}

TEST(ReplayMemory, AgeZeroIsTheNewest) {
  ReplayMemory memory(5, 2, 1);
  for (int n = 0; n < 3; ++n) push_numbered(memory, n);
  EXPECT_FALSE(memory.empty());
  ASSERT_EQ(memory.size(), 3u);
  expect_numbered(memory.at_age(0), 2);
  expect_numbered(memory.at_age(1), 1);
  expect_numbered(memory.at_age(2), 0);
}

TEST(ReplayMemory, OverwritesTheOldestWhenFull) {
  ReplayMemory memory(5, 2, 1);
  for (int n = 0; n < 12; ++n) {
    push_numbered(memory, n);
    ASSERT_LE(memory.size(), memory.capacity());
    ASSERT_EQ(memory.size(), std::min<std::size_t>(static_cast<std::size_t>(n) + 1, 5));
    for (std::size_t age = 0; age < memory.size(); ++age) {
      expect_numbered(memory.at_age(age), n - static_cast<int>(age));
    }
  }
  EXPECT_EQ(memory.capacity(), 5u);
  EXPECT_EQ(memory.states().cols(), 5);
}

TEST(ReplayMemory, RawColumnsFollowTheDocumentedLayout) {
  ReplayMemory memory(4, 2, 1);
  for (int n = 0; n < 7; ++n) push_numbered(memory, n);
  const std::size_t cap = memory.capacity();
  for (std::size_t age = 0; age < memory.size(); ++age) {
    const auto col = static_cast<Eigen::Index>((memory.head() + cap - 1 - age) % cap);
    EXPECT_EQ(memory.states().col(col), memory.at_age(age).state);
    EXPECT_EQ(memory.rewards()[col], memory.at_age(age).reward);
  }
}

TEST(ReplayMemory, ClearEmptiesIt) {
  ReplayMemory memory(3, 2, 1);
  for (int n = 0; n < 4; ++n) push_numbered(memory, n);
  memory.clear();
  EXPECT_TRUE(memory.empty());
  EXPECT_EQ(memory.capacity(), 3u);
  push_numbered(memory, 9);
  ASSERT_EQ(memory.size(), 1u);
  expect_numbered(memory.at_age(0), 9);
}

TEST(ReplayMemory, ZeroCapacityStoresNothing) {
  ReplayMemory memory(0, 2, 1);
  push_numbered(memory, 1);
  EXPECT_TRUE(memory.empty());
  EXPECT_EQ(memory.capacity(), 0u);
}

TEST(ReplayMemory, SampledAgesStayInRange) {
  Rng rng(1);
  for (double half_life : {0.1, 1.0, 3.0, 50.0, 1e6}) {
    for (int pushes : {1, 2, 7, 40, 130}) {
      ReplayMemory memory(100, 2, 1);
      for (int n = 0; n < pushes; ++n) push_numbered(memory, n);
      for (int draw = 0; draw < 2000; ++draw) {
        ASSERT_LT(memory.sample_age(rng, half_life), memory.size())
            << "half-life " << half_life << ", size " << memory.size();
      }
    }
  }
}

TEST(ReplayMemory, OneExperienceIsAlwaysAgeZero) {
  ReplayMemory memory(10, 2, 1);
  push_numbered(memory, 0);
  Rng rng(2);
  for (int draw = 0; draw < 1000; ++draw) EXPECT_EQ(memory.sample_age(rng, 2.0), 0u);
}

// P(age) ∝ 2^(-age / h) on [0, size): each observed frequency must lie within five standard
// errors of the law, and frequencies must fall with age.
void expect_geometric(std::size_t size, double half_life, std::uint64_t seed) {
  ReplayMemory memory(size, 2, 1);
  for (int n = 0; n < static_cast<int>(size); ++n) push_numbered(memory, n);
  Rng rng(seed);
  constexpr int kDraws = 200000;
  std::vector<int> counts(size, 0);
  for (int draw = 0; draw < kDraws; ++draw) ++counts[memory.sample_age(rng, half_life)];

  double norm = 0;
  for (std::size_t a = 0; a < size; ++a) norm += std::exp2(-static_cast<double>(a) / half_life);
  for (std::size_t a = 0; a < size; ++a) {
    const double p = std::exp2(-static_cast<double>(a) / half_life) / norm;
    const double observed = static_cast<double>(counts[a]) / kDraws;
    const double sigma = std::sqrt(p * (1 - p) / kDraws);
    EXPECT_NEAR(observed, p, 5 * sigma + 1e-9)
        << "age " << a << " of " << size << ", half-life " << half_life;
  }
  // Where the draws can resolve the difference (five standard errors), every age is drawn less
  // often than the one before; and one half-life on, the frequency halves.
  for (std::size_t a = 1; a < size; ++a) {
    const double p_before = std::exp2(-static_cast<double>(a - 1) / half_life) / norm;
    const double p = std::exp2(-static_cast<double>(a) / half_life) / norm;
    if (kDraws * (p_before - p) < 5 * std::sqrt(kDraws * (p_before + p))) break;
    EXPECT_LT(counts[a], counts[a - 1]) << "age " << a;
  }
  const auto h = static_cast<std::size_t>(half_life);
  if (static_cast<double>(h) == half_life && h < size) {
    EXPECT_NEAR(static_cast<double>(counts[h]) / counts[0], 0.5, 0.03);
  }
}

TEST(ReplayMemory, SampledAgesFollowTheGeometricLaw) {
  expect_geometric(20, 4.0, 11);
  expect_geometric(10, 1.0, 12);
  expect_geometric(50, 10.0, 13);
  expect_geometric(8, 100.0, 14);  // nearly uniform, truncated
}

// Regression: with a half-life beyond ~1e16, 2^(-1/h) rounds to 1, and the inverted CDF became
// 0/0, which cast NaN to an age (undefined; on x86 it always drew the oldest experience).
TEST(ReplayMemory, AnEnormousHalfLifeSamplesUniformly) {
  constexpr std::size_t kSize = 8;
  ReplayMemory memory(kSize, 2, 1);
  for (int n = 0; n < static_cast<int>(kSize); ++n) push_numbered(memory, n);
  for (double half_life : {1e17, 1e100, 1e300}) {
    Rng rng(16);
    constexpr int kDraws = 80000;
    std::vector<int> counts(kSize, 0);
    for (int draw = 0; draw < kDraws; ++draw) ++counts[memory.sample_age(rng, half_life)];
    const double p = 1.0 / kSize;
    for (std::size_t a = 0; a < kSize; ++a) {
      EXPECT_NEAR(static_cast<double>(counts[a]) / kDraws, p, 5 * std::sqrt(p * (1 - p) / kDraws))
          << "age " << a << ", half-life " << half_life;
    }
  }
}

TEST(ReplayMemory, TruncationKeepsTheLawOnAPartlyFilledMemory) {
  // Capacity 100 but only 6 stored: the law is renormalised over the 6.
  ReplayMemory memory(100, 2, 1);
  for (int n = 0; n < 6; ++n) push_numbered(memory, n);
  Rng rng(15);
  constexpr int kDraws = 100000;
  std::vector<int> counts(6, 0);
  for (int draw = 0; draw < kDraws; ++draw) ++counts[memory.sample_age(rng, 3.0)];
  double norm = 0;
  for (int a = 0; a < 6; ++a) norm += std::exp2(-a / 3.0);
  for (int a = 0; a < 6; ++a) {
    const double p = std::exp2(-a / 3.0) / norm;
    EXPECT_NEAR(static_cast<double>(counts[a]) / kDraws, p, 5 * std::sqrt(p * (1 - p) / kDraws));
  }
}

TEST(ReplayMemory, RestoreRoundTripsTheRawStorage) {
  ReplayMemory original(4, 2, 1);
  for (int n = 0; n < 6; ++n) push_numbered(original, n);
  ReplayMemory copy(1, 2, 1);
  ASSERT_TRUE(copy.restore(original.states(), original.actions(), original.rewards(),
                           original.next_states(), original.size(), original.head()));
  EXPECT_EQ(copy.size(), original.size());
  EXPECT_EQ(copy.capacity(), original.capacity());
  for (std::size_t age = 0; age < copy.size(); ++age) {
    expect_numbered(copy.at_age(age), 5 - static_cast<int>(age));
  }
  push_numbered(copy, 6);
  expect_numbered(copy.at_age(0), 6);
  expect_numbered(copy.at_age(3), 3);
}

TEST(ReplayMemory, RestoreRejectsMismatchedPieces) {
  ReplayMemory memory(3, 2, 1);
  for (int n = 0; n < 2; ++n) push_numbered(memory, n);
  const Matrix states = Matrix::Zero(2, 4), actions = Matrix::Zero(1, 4);
  const Matrix next_states = Matrix::Zero(2, 4);
  const Vector rewards = Vector::Zero(4);

  EXPECT_TRUE(ReplayMemory().restore(states, actions, rewards, next_states, 4, 3));
  EXPECT_FALSE(memory.restore(Matrix::Zero(2, 3), actions, rewards, next_states, 1, 0));
  EXPECT_FALSE(memory.restore(states, Matrix::Zero(1, 5), rewards, next_states, 1, 0));
  EXPECT_FALSE(memory.restore(states, actions, rewards, Matrix::Zero(2, 2), 1, 0));
  EXPECT_FALSE(memory.restore(states, actions, rewards, Matrix::Zero(3, 4), 1, 0));
  EXPECT_FALSE(memory.restore(states, actions, Vector::Zero(5), next_states, 1, 0));
  EXPECT_FALSE(memory.restore(states, actions, rewards, next_states, 5, 0));  // size > capacity
  EXPECT_FALSE(memory.restore(states, actions, rewards, next_states, 1, 4));  // head past the end
  EXPECT_FALSE(memory.restore(Matrix::Zero(2, 0), Matrix::Zero(1, 0), Vector::Zero(0),
                              Matrix::Zero(2, 0), 1, 0));  // no room for one
  EXPECT_FALSE(memory.restore(Matrix::Zero(2, 0), Matrix::Zero(1, 0), Vector::Zero(0),
                              Matrix::Zero(2, 0), 0, 1));

  // A rejected restore leaves the memory as it was.
  EXPECT_EQ(memory.capacity(), 3u);
  ASSERT_EQ(memory.size(), 2u);
  expect_numbered(memory.at_age(0), 1);
  expect_numbered(memory.at_age(1), 0);
}

}  // namespace
}  // namespace fido::rl
