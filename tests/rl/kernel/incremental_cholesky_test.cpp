// IncrementalCholesky: every incremental operation against a full factorisation of the same matrix.
#include "rl/kernel/incremental_cholesky.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include <Eigen/Cholesky>
#include <Eigen/LU>

#include "fido/rng.h"

namespace fido::rl::kernel {
namespace {

// A random symmetric positive definite matrix: B B^T / n + 0.1 I.
Eigen::MatrixXd random_spd(Rng& rng, Eigen::Index n) {
  Eigen::MatrixXd b(n, n);
  for (Eigen::Index i = 0; i < b.size(); ++i) b.data()[i] = rng.uniform(-1, 1);
  return b * b.transpose() / static_cast<double>(n) + 0.1 * Eigen::MatrixXd::Identity(n, n);
}

Eigen::MatrixXd reconstruct(const IncrementalCholesky& c) {
  const Eigen::MatrixXd l = c.factor().triangularView<Eigen::Lower>();
  return l * l.transpose();
}

TEST(IncrementalCholesky, AppendingRowByRowGivesTheFullFactor) {
  Rng rng(1);
  const Eigen::MatrixXd a = random_spd(rng, 20);
  IncrementalCholesky c(24);
  for (Eigen::Index n = 0; n < 20; ++n) {
    ASSERT_TRUE(c.append(a.col(n).head(n), a(n, n))) << n;
  }
  const Eigen::MatrixXd full = a.llt().matrixL();
  EXPECT_LT((Eigen::MatrixXd(c.factor().triangularView<Eigen::Lower>()) - full).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_NEAR(c.log_determinant(), std::log(a.determinant()), 1e-9);
}

TEST(IncrementalCholesky, RemovingTheFirstGivesTheFactorOfTheTrailingBlock) {
  Rng rng(2);
  const Eigen::MatrixXd a = random_spd(rng, 30);
  IncrementalCholesky c(30);
  ASSERT_TRUE(c.factor(a));
  // Remove the oldest ten, one at a time, and compare each time with a fresh factorisation.
  for (Eigen::Index k = 1; k <= 10; ++k) {
    c.remove_first();
    ASSERT_EQ(c.size(), static_cast<std::size_t>(30 - k));
    const Eigen::MatrixXd block = a.bottomRightCorner(30 - k, 30 - k);
    const Eigen::MatrixXd full = block.llt().matrixL();
    ASSERT_LT((Eigen::MatrixXd(c.factor().triangularView<Eigen::Lower>()) - full).cwiseAbs().maxCoeff(), 1e-11) << k;
  }
}

TEST(IncrementalCholesky, AFifoWindowStaysExactOverManyTurns) {
  // The learner's use: a window of 16 sliding over 200 points, append and remove each step.
  Rng rng(3);
  const Eigen::MatrixXd a = random_spd(rng, 200);
  IncrementalCholesky c(16);
  Eigen::Index first = 0;
  for (Eigen::Index n = 0; n < 200; ++n) {
    if (c.size() == 16) {
      c.remove_first();
      ++first;
    }
    const Eigen::Index k = n - first;
    ASSERT_TRUE(c.append(a.col(n).segment(first, k), a(n, n))) << n;
  }
  const Eigen::MatrixXd window = a.bottomRightCorner(16, 16);
  EXPECT_LT((reconstruct(c) - window).cwiseAbs().maxCoeff(), 1e-10);
}

TEST(IncrementalCholesky, SolvesAgainstTheMatrix) {
  Rng rng(4);
  const Eigen::MatrixXd a = random_spd(rng, 12);
  IncrementalCholesky c(12);
  ASSERT_TRUE(c.factor(a));
  Eigen::VectorXd b(12);
  for (Eigen::Index i = 0; i < 12; ++i) b(i) = rng.uniform(-1, 1);
  Eigen::VectorXd x = b;
  c.solve(x);
  EXPECT_LT((a * x - b).cwiseAbs().maxCoeff(), 1e-12);
  Eigen::VectorXd z = b;
  c.solve_lower(z);
  EXPECT_LT((Eigen::MatrixXd(c.factor().triangularView<Eigen::Lower>()) * z - b).cwiseAbs().maxCoeff(), 1e-12);
}

TEST(IncrementalCholesky, RefusesWhatIsNotPositiveDefiniteAndAFullFactor) {
  IncrementalCholesky c(2);
  Eigen::MatrixXd singular(2, 2);
  singular << 1, 1, 1, 1;
  EXPECT_FALSE(c.factor(singular));
  EXPECT_EQ(c.size(), 0u);
  ASSERT_TRUE(c.append(Eigen::VectorXd(0), 1.0));
  // A new point identical to the first: pivot 0.
  EXPECT_FALSE(c.append(Eigen::VectorXd::Ones(1), 1.0));
  EXPECT_EQ(c.size(), 1u);
  ASSERT_TRUE(c.append(Eigen::VectorXd::Constant(1, 0.5), 1.0));
  EXPECT_FALSE(c.append(Eigen::VectorXd::Zero(2), 1.0)) << "full";
}

TEST(IncrementalCholesky, RestoreRoundTripsAndRejectsBadPivots) {
  Rng rng(5);
  IncrementalCholesky c(8);
  ASSERT_TRUE(c.factor(random_spd(rng, 6)));
  std::vector<double> lower(21);
  c.lower_triangle(lower.data());
  IncrementalCholesky d(8);
  ASSERT_TRUE(d.restore(6, lower.data()));
  EXPECT_EQ(Eigen::MatrixXd(d.factor().triangularView<Eigen::Lower>()),
            Eigen::MatrixXd(c.factor().triangularView<Eigen::Lower>()));
  lower[2] = -1;  // the second pivot
  EXPECT_FALSE(d.restore(6, lower.data()));
  lower[2] = std::nan("");
  EXPECT_FALSE(d.restore(6, lower.data()));
  EXPECT_FALSE(d.restore(9, lower.data())) << "over the capacity";
}

}  // namespace
}  // namespace fido::rl::kernel
