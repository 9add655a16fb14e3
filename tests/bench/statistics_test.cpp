// Quantiles of iterations with unsolved runs as +infinity, and the solved-share curve.
#include "fido/bench/statistics.h"

#include <gtest/gtest.h>

#include <optional>
#include <vector>

namespace {

using fido::bench::iteration_quantile;
using fido::bench::solved_count;
using fido::bench::solved_share_curve;
using Runs = std::vector<std::optional<std::size_t>>;
constexpr auto kUnsolved = std::nullopt;

TEST(IterationQuantile, MedianOfAllSolvedIsTheNearestRank) {
  const Runs runs = {9, 1, 5, 3, 7};
  EXPECT_EQ(iteration_quantile(runs, 0.5), std::optional<std::size_t>(5));
  EXPECT_EQ(iteration_quantile(runs, 0.9), std::optional<std::size_t>(9));
  EXPECT_EQ(iteration_quantile(runs, 1.0), std::optional<std::size_t>(9));
}

TEST(IterationQuantile, UnsolvedRunsCountAsInfinity) {
  // 10 runs, 4 unsolved: the 5th smallest is the 5th solved.
  const Runs runs = {kUnsolved, 6, 2, kUnsolved, 4, 1, kUnsolved, 3, 5, kUnsolved};
  EXPECT_EQ(iteration_quantile(runs, 0.5), std::optional<std::size_t>(5));
  EXPECT_EQ(iteration_quantile(runs, 0.9), std::nullopt);
  EXPECT_EQ(solved_count(runs), 6u);
}

TEST(IterationQuantile, MedianIsDefinedWithHalfUnsolvedAndNullWithMore) {
  const Runs half = {1, 2, 3, 4, 5, kUnsolved, kUnsolved, kUnsolved, kUnsolved, kUnsolved};
  EXPECT_EQ(iteration_quantile(half, 0.5), std::optional<std::size_t>(5));
  const Runs more = {1, 2, 3, 4, kUnsolved, kUnsolved, kUnsolved, kUnsolved, kUnsolved,
                     kUnsolved};
  EXPECT_EQ(iteration_quantile(more, 0.5), std::nullopt);
  const Runs odd = {1, 2, kUnsolved};  // 1 of 3 unsolved: the median (rank 2) is 2
  EXPECT_EQ(iteration_quantile(odd, 0.5), std::optional<std::size_t>(2));
  const Runs odd_more = {1, kUnsolved, kUnsolved};
  EXPECT_EQ(iteration_quantile(odd_more, 0.5), std::nullopt);
}

TEST(IterationQuantile, P90IsNullWithMoreThanTenPercentUnsolved) {
  Runs runs;
  for (std::size_t i = 1; i <= 400; ++i) runs.push_back(i);
  EXPECT_EQ(iteration_quantile(runs, 0.9), std::optional<std::size_t>(360));
  for (std::size_t i = 0; i < 40; ++i) runs[399 - i] = kUnsolved;  // exactly 10 %
  EXPECT_EQ(iteration_quantile(runs, 0.9), std::optional<std::size_t>(360));
  runs[0] = kUnsolved;  // 41 unsolved
  EXPECT_EQ(iteration_quantile(runs, 0.9), std::nullopt);
  EXPECT_EQ(iteration_quantile(runs, 0.5), std::optional<std::size_t>(201));
}

TEST(IterationQuantile, NoRunsOrAllUnsolvedIsNull) {
  EXPECT_EQ(iteration_quantile(Runs{}, 0.5), std::nullopt);
  EXPECT_EQ(iteration_quantile(Runs{kUnsolved, kUnsolved}, 0.5), std::nullopt);
  EXPECT_THROW(iteration_quantile(Runs{1}, 0.0), std::invalid_argument);
}

TEST(SolvedShareCurve, IsTheCumulativeShareByIteration) {
  const Runs runs = {1, 3, 3, kUnsolved};
  const auto curve = solved_share_curve(runs, 5);
  ASSERT_EQ(curve.size(), 5u);
  EXPECT_DOUBLE_EQ(curve[0], 0.25);
  EXPECT_DOUBLE_EQ(curve[1], 0.25);
  EXPECT_DOUBLE_EQ(curve[2], 0.75);
  EXPECT_DOUBLE_EQ(curve[3], 0.75);
  EXPECT_DOUBLE_EQ(curve[4], 0.75);
}

}  // namespace
