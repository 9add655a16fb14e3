// WireFitter (Eq. 4): a finite-difference check of every partial derivative, the max-of-wires
// property, and argument checks.
#include "fido/rl/wire_fitting.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <stdexcept>
#include <string>
#include <tuple>

#include "fido/rng.h"
#include "scalar_tolerance.h"

namespace fido::rl {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();
using fido::testing::actual_step;
using fido::testing::by_scalar;
// Rounding noise of a value of order 1 after Eq. 4's handful of sums and
// divisions.
constexpr double kRounding = by_scalar(1e-12, 1e-6);

// Random wires in [-1, 1]^dims with values in [-1, 1], the best of them ahead of the rest by at
// least `margin` (so that a small perturbation cannot change which wire is best).
Matrix random_wires(Rng& rng, Eigen::Index dims, Eigen::Index n, double margin = 0.0) {
  Matrix wires(dims + 1, n);
  for (Eigen::Index i = 0; i < wires.size(); ++i)
    wires.data()[i] = static_cast<Scalar>(rng.uniform(-1, 1));
  if (n > 1 && margin > 0) {
    const auto best = static_cast<Eigen::Index>(rng.below(static_cast<std::size_t>(n)));
    double others = -INFINITY;
    for (Eigen::Index i = 0; i < n; ++i) {
      if (i != best)
        others = std::max(others, static_cast<double>(wires(dims, i)));
    }
    wires(dims, best) =
        static_cast<Scalar>(others + margin + rng.uniform(0, 0.5));
  }
  return wires;
}

Vector random_action(Rng& rng, Eigen::Index dims, double lo = -1.2, double hi = 1.2) {
  Vector a(dims);
  for (Eigen::Index i = 0; i < dims; ++i)
    a[i] = static_cast<Scalar>(rng.uniform(lo, hi));
  return a;
}

double min_squared_distance(const Vector& action, const Matrix& wires) {
  const Eigen::Index dims = wires.rows() - 1;
  double best = INFINITY;
  for (Eigen::Index i = 0; i < wires.cols(); ++i) {
    best = std::min(
        best,
        static_cast<double>((action - wires.col(i).head(dims)).squaredNorm()));
  }
  return best;
}

// Eq. 4 written out independently of the library.
double interpolate(const Vector& action, const Matrix& wires, double c, double k) {
  const Eigen::Index dims = wires.rows() - 1;
  const double q_max = wires.row(dims).maxCoeff();
  double num = 0, den = 0;
  for (Eigen::Index i = 0; i < wires.cols(); ++i) {
    const double d =
        (action - wires.col(i).head(dims)).squaredNorm() + c * (q_max - wires(dims, i)) + k;
    num += wires(dims, i) / d;
    den += 1 / d;
  }
  return num / den;
}

using GradientCase = std::tuple<int, int, double, double>;  // dims, wires, smoothing, k

class WireFitterGradient : public ::testing::TestWithParam<GradientCase> {};

TEST_P(WireFitterGradient, MatchesCentralDifferencesForEveryWireComponent) {
  const auto [dims, n, c, k] = GetParam();
  const WireFitter fitter(c, k);
  Rng rng(static_cast<std::uint64_t>(dims * 1000 + n * 10) + static_cast<std::uint64_t>(c * 100));
  const double h = fido::testing::kFiniteDifferenceStep;

  for (int trial = 0; trial < 5; ++trial) {
    Matrix wires = random_wires(rng, dims, n, 0.05);
    // Keep the action a little away from every wire so that d_i >= 0.01 and the central difference
    // is accurate.
    Vector action = random_action(rng, dims);
    while (min_squared_distance(action, wires) < 0.01) action = random_action(rng, dims);

    Matrix gradient;
    const Scalar value = fitter.value_and_gradient(action, wires, gradient);
    ASSERT_EQ(gradient.rows(), wires.rows());
    ASSERT_EQ(gradient.cols(), wires.cols());
    EXPECT_NEAR(value, fitter.value(action, wires), by_scalar(1e-14, 1e-6));

    const std::size_t best = WireFitter::best_wire(wires);
    double largest = 0;
    for (Eigen::Index i = 0; i < wires.cols(); ++i) {
      for (Eigen::Index r = 0; r < wires.rows(); ++r) {
        const Scalar saved = wires(r, i);
        wires(r, i) = static_cast<Scalar>(saved + h);
        const double up = fitter.value(action, wires);
        ASSERT_EQ(WireFitter::best_wire(wires), best) << "the step changed the best wire";
        wires(r, i) = static_cast<Scalar>(saved - h);
        const double down = fitter.value(action, wires);
        ASSERT_EQ(WireFitter::best_wire(wires), best) << "the step changed the best wire";
        wires(r, i) = saved;
        const double numeric = (up - down) / actual_step(saved, h);
        largest = std::max(largest, std::abs(numeric));
        EXPECT_NEAR(gradient(r, i), numeric,
                    by_scalar(1e-6, 1e-3) +
                        by_scalar(1e-5, 1e-2) * std::abs(numeric))
            << (r == dims ? "q" : "action component ")
            << (r == dims ? "" : std::to_string(r)) << " of wire " << i
            << (static_cast<std::size_t>(i) == best ? " (best)" : "")
            << ", trial " << trial;
      }
    }
    EXPECT_GT(largest, 1e-3) << "the value does not depend on the wires: the check is vacuous";
  }
}

std::string gradient_case_name(const ::testing::TestParamInfo<GradientCase>& param_info) {
  const auto [dims, n, c, k] = param_info.param;
  std::string name = std::to_string(dims) + "d_" + std::to_string(n) + "wires_c" +
                     std::to_string(std::lround(c * 1000)) + "milli_k1e_minus" +
                     std::to_string(std::lround(-std::log10(k)));
  return name;
}

INSTANTIATE_TEST_SUITE_P(DimsWiresAndSmoothing, WireFitterGradient,
                         ::testing::Combine(::testing::Values(1, 2, 3, 4),
                                            ::testing::Values(1, 2, 3, 6),
                                            ::testing::Values(0.0, 0.01, 0.5, 2.0),
                                            ::testing::Values(1e-4, 1e-1)),
                         gradient_case_name);

TEST(WireFitter, ValueIsEquation4) {
  Rng rng(3);
  for (double c : {0.0, 0.01, 1.0}) {
    const WireFitter fitter(c, 1e-3);
    for (int trial = 0; trial < 50; ++trial) {
      const auto dims = static_cast<Eigen::Index>(1 + rng.below(4));
      const Matrix wires = random_wires(rng, dims, static_cast<Eigen::Index>(1 + rng.below(8)));
      const Vector action = random_action(rng, dims);
      EXPECT_NEAR(fitter.value(action, wires),
                  interpolate(action, wires, c, 1e-3), kRounding);
    }
  }
}

TEST(WireFitter, ValueAndGradientResizesTheGradient) {
  const WireFitter fitter;
  Rng rng(4);
  const Matrix wires = random_wires(rng, 3, 5);
  Matrix gradient(1, 1);
  fitter.value_and_gradient(random_action(rng, 3), wires, gradient);
  EXPECT_EQ(gradient.rows(), 4);
  EXPECT_EQ(gradient.cols(), 5);
}

TEST(WireFitter, NeverExceedsTheBestWireOnADenseGrid) {
  Rng rng(5);
  for (double c : {0.0, 0.01, 0.5}) {
    for (double k : {1e-4, 1e-2}) {
      const WireFitter fitter(c, k);
      const Matrix wires = random_wires(rng, 2, 7);
      const double q_max = wires.row(2).maxCoeff();
      const double q_min = wires.row(2).minCoeff();
      Vector a(2);
      for (int x = 0; x <= 100; ++x) {
        for (int y = 0; y <= 100; ++y) {
          a << -1.5 + 0.03 * x, -1.5 + 0.03 * y;
          const double q = fitter.value(a, wires);
          ASSERT_LE(q, q_max + kRounding)
              << "at (" << a[0] << ", " << a[1] << ")";
          ASSERT_GE(q, q_min - kRounding)
              << "at (" << a[0] << ", " << a[1] << ")";
        }
      }
    }
  }
}

TEST(WireFitter, NeverExceedsTheBestWireAtRandomActions) {
  Rng rng(6);
  const WireFitter fitter(0.01, 1e-4);
  for (int trial = 0; trial < 200; ++trial) {
    const auto dims = static_cast<Eigen::Index>(1 + rng.below(4));
    const Matrix wires = random_wires(rng, dims, static_cast<Eigen::Index>(1 + rng.below(10)));
    const double q_max = wires.row(dims).maxCoeff();
    for (int n = 0; n < 50; ++n) {
      ASSERT_LE(fitter.value(random_action(rng, dims, -3, 3), wires),
                q_max + kRounding);
    }
  }
}

// At the best wire's action, q_max - Q = Σ_{i≠m} (q_max - q_i)/d_i / Σ_i 1/d_i, with d_m = k, so
// the gap is at most k Σ_{i≠m} (q_max - q_i) / (|a_m - a_i|² + c (q_max - q_i)): of order k.
TEST(WireFitter, AtTheBestWireTheValueIsTheBestQUpToOrderK) {
  Rng rng(7);
  for (double c : {0.0, 0.01, 1.0}) {
    for (int trial = 0; trial < 20; ++trial) {
      const auto dims = static_cast<Eigen::Index>(1 + rng.below(4));
      // The other wires stand clear of the best one, so that for small k the 1/k term dominates.
      Matrix wires;
      Eigen::Index m = 0;
      Vector at_best;
      double clearance = 0;
      while (clearance < 0.05) {
        wires = random_wires(rng, dims, 5, 0.05);
        m = static_cast<Eigen::Index>(WireFitter::best_wire(wires));
        at_best = wires.col(m).head(dims);
        Matrix others(dims + 1, 4);
        for (Eigen::Index i = 0, j = 0; i < wires.cols(); ++i) {
          if (i != m) others.col(j++) = wires.col(i);
        }
        clearance = min_squared_distance(at_best, others);
      }
      const double q_max = wires(dims, m);

      double bound_over_k = 0;
      for (Eigen::Index i = 0; i < wires.cols(); ++i) {
        if (i == m) continue;
        const double gap = q_max - wires(dims, i);
        bound_over_k += gap / ((at_best - wires.col(i).head(dims)).squaredNorm() + c * gap);
      }

      double previous_gap = 0;
      for (double k : {1e-2, 1e-3, 1e-4, 1e-5}) {
        const double gap = q_max - WireFitter(c, k).value(at_best, wires);
        EXPECT_GE(gap, -kRounding);
        EXPECT_LE(gap, k * bound_over_k + kRounding)
            << "k = " << k << ", c = " << c;
        if (k < 1e-3 && gap > 10 * kRounding) {
          // Ten times smaller k, about ten times smaller gap.
          EXPECT_NEAR(previous_gap / gap, 10.0, 1.5) << "k = " << k << ", c = " << c;
        }
        previous_gap = gap;
      }
    }
  }
}

TEST(WireFitter, OneWireGivesItsValueEverywhere) {
  const WireFitter fitter;
  Matrix wire(3, 1);
  wire << 0.3, -0.2, 1.75;
  Rng rng(8);
  for (int n = 0; n < 20; ++n) {
    EXPECT_NEAR(fitter.value(random_action(rng, 2, -5, 5), wire), 1.75,
                kRounding);
  }
}

TEST(WireFitter, BestWireIsTheFirstOfTheGreatest) {
  Matrix wires(2, 5);
  wires << 0, 1, 2, 3, 4,  //
      0.5, 2.0, -1.0, 2.0, 1.9;
  EXPECT_EQ(WireFitter::best_wire(wires), 1u);
  wires(1, 4) = 2.5;
  EXPECT_EQ(WireFitter::best_wire(wires), 4u);
}

TEST(WireFitter, NearerWiresWeighMore) {
  const WireFitter fitter(0.0, 1e-3);
  Matrix wires(2, 2);
  wires << -1, 1,  //
      0, 1;
  Vector a(1);
  a << 0.9;
  EXPECT_GT(fitter.value(a, wires), 0.9);
  a << -0.9;
  EXPECT_LT(fitter.value(a, wires), 0.1);
  a << 0.0;
  EXPECT_NEAR(fitter.value(a, wires), 0.5, kRounding);
}

TEST(WireFitter, ConstructorRejectsBadSmoothingAndK) {
  EXPECT_THROW(WireFitter(-0.01, 1e-4), std::invalid_argument);
  EXPECT_THROW(WireFitter(kNaN, 1e-4), std::invalid_argument);
  EXPECT_THROW(WireFitter(kInf, 1e-4), std::invalid_argument);
  EXPECT_THROW(WireFitter(0.01, 0.0), std::invalid_argument);
  EXPECT_THROW(WireFitter(0.01, -1e-4), std::invalid_argument);
  EXPECT_THROW(WireFitter(0.01, kNaN), std::invalid_argument);
  EXPECT_THROW(WireFitter(0.01, kInf), std::invalid_argument);
  EXPECT_NO_THROW(WireFitter(0.0, 1e-4));
  const WireFitter fitter(0.25, 0.5);
  EXPECT_EQ(fitter.smoothing(), 0.25);
  EXPECT_EQ(fitter.k(), 0.5);
}

}  // namespace
}  // namespace fido::rl
