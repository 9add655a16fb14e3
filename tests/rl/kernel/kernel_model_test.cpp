// The kernel learner's model parts: the combined kernel, the transition model against a dense
// Gaussian process, the action searches (a finite-difference check of the gradient they climb) and
// the hyperparameter search against brute force.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

#include <Eigen/Cholesky>
#include <Eigen/LU>
#include <Eigen/Eigenvalues>

#include "fido/rng.h"
#include "rl/kernel/action_search.h"
#include "rl/kernel/combined_kernel.h"
#include "rl/kernel/hyperparameter_search.h"
#include "rl/kernel/transition_model.h"

namespace fido::rl::kernel {
namespace {

const KernelShape kShape{2, 2, 1.0, 0.1};  // 2 state and 2 action dimensions
// A shared action weight of 0.3, and a local scale of 1.7 (the local part's prior variance 1.7).
const Hyperparameters kH{0.5, 0.8, 0.1, 0.03, 2, 0.3, 1.7};

std::vector<double> random_point(Rng& rng, std::size_t dims) {
  std::vector<double> x(dims);
  for (double& v : x) v = rng.uniform(-1, 1);
  return x;
}

// The model after `count` random points with targets from a smooth function.
TransitionModel filled_model(std::size_t capacity, std::size_t count, std::uint64_t seed) {
  TransitionModel model(kShape, capacity, kH);
  Rng rng(seed);
  for (std::size_t i = 0; i < count; ++i) {
    const auto x = random_point(rng, 4);
    const auto next = random_point(rng, 2);
    model.add(x, 0.0, next, std::sin(2 * x[0]) * x[2] - 0.5 * (x[3] - 0.3) * (x[3] - 0.3));
  }
  model.update_alpha();
  return model;
}

TEST(CombinedKernel, MatchesItsFormula) {
  const double x[] = {0.2, -0.4, 0.5, -1.0};
  const double y[] = {-0.1, 0.3, 0.1, 0.7};
  const double ds = 0.09 + 0.49, da = 0.16 + 2.89, dot = -0.02 - 0.12, uu = 0.05 - 0.7;
  const double p = (1 + dot) * (1 + dot);
  const double expected =
      (1.7 * std::exp(-ds / (2 * 0.25)) + 0.3) * std::exp(-da / (2 * 0.64)) + 0.1 * (p + (p - 1 + 0.1) * uu);
  EXPECT_NEAR(kernel(kShape, kH, x, y), expected, 1e-14);
  EXPECT_DOUBLE_EQ(kernel(kShape, kH, x, y), kernel(kShape, kH, y, x));
  EXPECT_DOUBLE_EQ(polynomial(0.5, 3), 3.375);
}

TEST(CombinedKernel, GramMatricesArePositiveDefinite) {
  Rng rng(7);
  for (std::size_t degree : {1, 2, 3}) {
    Hyperparameters h = kH;
    h.state_degree = degree;
    Eigen::MatrixXd k(40, 40);
    std::vector<std::vector<double>> xs;
    for (int i = 0; i < 40; ++i) xs.push_back(random_point(rng, 4));
    for (int i = 0; i < 40; ++i) {
      for (int j = 0; j < 40; ++j) k(i, j) = kernel(kShape, h, xs[i].data(), xs[j].data());
    }
    Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(k);
    EXPECT_GT(eig.eigenvalues().minCoeff(), -1e-9) << "degree " << degree;
  }
}

TEST(TransitionModel, MatchesADenseGaussianProcessAfterPointsLeave) {
  // Capacity 25, 60 points: 35 have left through the downdate.
  const TransitionModel model = filled_model(25, 60, 11);
  ASSERT_EQ(model.size(), 25u);
  const auto inputs = model.inputs();
  Eigen::MatrixXd a(25, 25);
  for (int i = 0; i < 25; ++i) {
    for (int j = 0; j < 25; ++j) a(i, j) = kernel(kShape, kH, inputs.col(i).data(), inputs.col(j).data());
  }
  a.diagonal().array() += kH.noise_variance;
  const Eigen::LLT<Eigen::MatrixXd> llt(a);
  const Eigen::VectorXd alpha = llt.solve(Eigen::VectorXd(model.targets()));
  Rng rng(12);
  for (int t = 0; t < 10; ++t) {
    const auto x = random_point(rng, 4);
    Eigen::VectorXd k(25);
    for (int i = 0; i < 25; ++i) k(i) = kernel(kShape, kH, inputs.col(i).data(), x.data());
    EXPECT_NEAR(model.mean(x.data()), k.dot(alpha), 1e-9);
    const double variance = kernel(kShape, kH, x.data(), x.data()) - k.dot(llt.solve(k));
    EXPECT_NEAR(model.variance(x.data()), variance, 1e-9);
  }
}

TEST(TransitionModel, KeepsTheNewestAndRefactors) {
  TransitionModel model = filled_model(30, 20, 13);
  const std::vector<double> newest(model.input(19), model.input(19) + 4);
  model.keep_newest(5);
  ASSERT_EQ(model.size(), 5u);
  EXPECT_EQ(std::vector<double>(model.input(4), model.input(4) + 4), newest);
  model.update_alpha();
  // The posterior at a stored input is close to its target (noise 0.03).
  EXPECT_NEAR(model.mean(model.input(4)), model.target(4), 0.2);
  model.keep_newest(0);  // at least one stays
  EXPECT_EQ(model.size(), 1u);
}

TEST(TransitionModel, DuplicatePointsStillFactor) {
  TransitionModel model(kShape, 10, kH);
  const std::vector<double> x = {0.1, 0.2, 0.3, 0.4}, next = {0, 0};
  for (int i = 0; i < 10; ++i) model.add(x, 1.0, next, 1.0);
  model.update_alpha();
  EXPECT_TRUE(std::isfinite(model.mean(x.data())));
  EXPECT_NEAR(model.mean(x.data()), 1.0, 0.1);
}

// The dense GP over `model`'s points other than [skip_begin, skip_end), each with its noise scale:
// the posterior mean and variance of the latent function at x.
struct Dense {
  double mean, variance;
};
Dense dense_without(const TransitionModel& model, Eigen::Index skip_begin, Eigen::Index skip_end, const double* x) {
  std::vector<Eigen::Index> kept;
  for (Eigen::Index i = 0; i < static_cast<Eigen::Index>(model.size()); ++i) {
    if (i < skip_begin || i >= skip_end) kept.push_back(i);
  }
  const auto n = static_cast<Eigen::Index>(kept.size());
  Eigen::MatrixXd a(n, n);
  Eigen::VectorXd y(n), k(n);
  for (Eigen::Index i = 0; i < n; ++i) {
    for (Eigen::Index j = 0; j < n; ++j) {
      a(i, j) = kernel(kShape, kH, model.input(static_cast<std::size_t>(kept[i])), model.input(static_cast<std::size_t>(kept[j])));
    }
    a(i, i) += kH.noise_variance * model.noise_scale(static_cast<std::size_t>(kept[i]));
    y(i) = model.target(static_cast<std::size_t>(kept[i]));
    k(i) = kernel(kShape, kH, model.input(static_cast<std::size_t>(kept[i])), x);
  }
  const Eigen::LLT<Eigen::MatrixXd> llt(a);
  return {k.dot(llt.solve(y)), kernel(kShape, kH, x, x) - k.dot(llt.solve(k))};
}

TEST(TransitionModel, PerPointNoiseScalesEnterTheFactor) {
  // A point of noise scale s has noise variance noise * s: against the dense GP, as above.
  TransitionModel model(kShape, 12, kH);
  Rng rng(31);
  for (std::size_t i = 0; i < 12; ++i) {
    const auto x = random_point(rng, 4);
    const double scale = 1.0 + static_cast<double>(i % 4) * 7.0;
    model.add(x, 0.1, random_point(rng, 2), std::cos(3 * x[0]) * x[3], {scale, 0.5, i < 6 ? 0u : 3u});
  }
  model.update_alpha();
  for (int t = 0; t < 5; ++t) {
    const auto x = random_point(rng, 4);
    const Dense d = dense_without(model, 0, 0, x.data());
    EXPECT_NEAR(model.mean(x.data()), d.mean, 1e-9);
    EXPECT_NEAR(model.variance(x.data()), d.variance, 1e-9);
  }
  // Scales changed in place take effect when the model factors again.
  for (std::size_t i = 0; i < 12; ++i) model.set_noise_scale(i, 2.0);
  model.factor_again();
  model.update_alpha();
  const auto x = random_point(rng, 4);
  EXPECT_NEAR(model.mean(x.data()), dense_without(model, 0, 0, x.data()).mean, 1e-9);
}

TEST(TransitionModel, ReassignCreditMatchesTheLeaveGroupOutPosterior) {
  // 10 points alone, then a group of 4 (id 7) and one of 3 (id 8), each member with its delay
  // weight w and noise scale 1 / w; targets hold a discounted next value beside the reward.
  TransitionModel model(kShape, 30, kH);
  Rng rng(41);
  const auto response = [](const std::vector<double>& x) { return std::sin(2 * x[0]) * x[2] + 0.4 * x[3]; };
  for (int i = 0; i < 10; ++i) {
    const auto x = random_point(rng, 4);
    model.add(x, response(x), random_point(rng, 2), response(x) + 0.1);
  }
  const std::vector<std::vector<double>> weights = {{0.1, 0.4, 0.4, 0.1}, {0.5, 0.3, 0.2}};
  const double rewards[] = {0.6, -0.3};
  for (std::size_t g = 0; g < 2; ++g) {
    for (double w : weights[g]) {
      const auto x = random_point(rng, 4);
      model.add(x, rewards[g], random_point(rng, 2), rewards[g] + 0.25 * x[1], {1 / w, w, 7 + g});
    }
  }
  model.update_alpha();
  const double sd = 0.2;
  // Expected: rho_j ∝ w_j N(r; m_j, v_j + sd^2) from the dense GP without the group.
  std::vector<double> expected;
  Eigen::Index begin = 10;
  for (std::size_t g = 0; g < 2; ++g) {
    const auto m = static_cast<Eigen::Index>(weights[g].size());
    std::vector<double> p;
    double sum = 0;
    for (Eigen::Index k = 0; k < m; ++k) {
      const auto i = static_cast<std::size_t>(begin + k);
      const Dense d = dense_without(model, begin, begin + m, model.input(i));
      const double immediate = d.mean - (model.target(i) - model.reward(i));
      const double variance = d.variance + sd * sd;
      const double z = model.reward(i) - immediate;
      p.push_back(weights[g][static_cast<std::size_t>(k)] * std::exp(-0.5 * z * z / variance) / std::sqrt(variance));
      sum += p.back();
    }
    for (double v : p) expected.push_back(1 / std::max(v / sum, kMinResponsibility));
    begin += m;
  }
  ASSERT_TRUE(model.reassign_credit(sd));
  for (std::size_t i = 0; i < 10; ++i) EXPECT_EQ(model.noise_scale(i), 1.0) << "a point alone keeps its noise";
  for (std::size_t j = 0; j < expected.size(); ++j) {
    EXPECT_NEAR(model.noise_scale(10 + j), expected[j], 1e-7 * expected[j]) << "member " << j;
  }
  // The factor follows the new scales.
  model.update_alpha();
  const auto x = random_point(rng, 4);
  EXPECT_NEAR(model.mean(x.data()), dense_without(model, 0, 0, x.data()).mean, 1e-9);
  // A second E-step from the same targets and the new scales moves them again, but a group of one
  // and points alone never change.
  TransitionModel alone(kShape, 5, kH);
  for (int i = 0; i < 5; ++i) {
    const auto xi = random_point(rng, 4);
    alone.add(xi, 0.2, random_point(rng, 2), 0.2, {1.0, 1.0, i == 4 ? 9u : 0u});
  }
  alone.update_alpha();
  EXPECT_FALSE(alone.reassign_credit(sd));
}

TEST(TransitionModel, CreditFollowsThePointsWhenTheOldestLeave) {
  TransitionModel model(kShape, 4, kH);
  Rng rng(51);
  for (std::uint64_t i = 1; i <= 6; ++i) {
    model.add(random_point(rng, 4), 0.0, random_point(rng, 2), 0.0,
              {static_cast<double>(i), 1.0 / static_cast<double>(i), i});
  }
  for (std::size_t i = 0; i < 4; ++i) {
    EXPECT_EQ(model.group(i), i + 3);
    EXPECT_EQ(model.noise_scale(i), static_cast<double>(i + 3));
    EXPECT_EQ(model.credit_weight(i), 1.0 / static_cast<double>(i + 3));
  }
  model.keep_newest(2);
  EXPECT_EQ(model.group(0), 5u);
  EXPECT_EQ(model.noise_scale(1), 6.0);
}

TEST(ActionSearch, GradientMatchesFiniteDifferences) {
  const TransitionModel model = filled_model(40, 40, 21);
  ActionSearch search(kShape, 40, 32);
  Rng rng(22);
  Eigen::VectorXd gradient, ignored;
  for (int t = 0; t < 10; ++t) {
    const auto s = random_point(rng, 2);
    const auto u = random_point(rng, 2);
    search.mean_and_gradient(model, s, u, gradient);
    for (int d = 0; d < 2; ++d) {
      auto up = u, down = u;
      up[d] += 1e-6;
      down[d] -= 1e-6;
      const double numeric =
          (search.mean_and_gradient(model, s, up, ignored) - search.mean_and_gradient(model, s, down, ignored)) / 2e-6;
      EXPECT_NEAR(gradient(d), numeric, 1e-6 * std::max(1.0, std::abs(numeric))) << t << " " << d;
    }
    // And the mean is the model's.
    std::vector<double> x = {s[0], s[1], u[0], u[1]};
    EXPECT_NEAR(search.mean_and_gradient(model, s, u, ignored), model.mean(x.data()), 1e-12);
  }
}

TEST(ActionSearch, GreedyFindsTheMaximumOfTheMean) {
  const TransitionModel model = filled_model(60, 60, 31);
  ActionSearch search(kShape, 60, 32);
  Rng rng(32);
  for (int t = 0; t < 5; ++t) {
    const auto s = random_point(rng, 2);
    std::vector<double> u(2);
    const double best = search.greedy(model, s, u);
    // Brute force on a fine grid: the search is within a small margin of it, and says truly what
    // the mean is at its answer.
    double brute = -1e300;
    for (int i = 0; i <= 100; ++i) {
      for (int j = 0; j <= 100; ++j) {
        const std::vector<double> x = {s[0], s[1], -1 + 0.02 * i, -1 + 0.02 * j};
        brute = std::max(brute, model.mean(x.data()));
      }
    }
    const std::vector<double> x = {s[0], s[1], u[0], u[1]};
    EXPECT_NEAR(best, model.mean(x.data()), 1e-9);
    EXPECT_GT(best, brute - 0.02 * std::max(1.0, std::abs(brute))) << t;
    EXPECT_LE(std::abs(u[0]), 1.0);
    EXPECT_LE(std::abs(u[1]), 1.0);
  }
}

TEST(ActionSearch, OptimismGoesWhereTheModelHasNotBeen) {
  // Every point at u = (-1, -1) with target 0: the mean is ~0 everywhere nearby, so the optimistic
  // action is far from the explored corner, and the greedy one has no reason to be.
  TransitionModel model(kShape, 20, kH);
  const std::vector<double> next = {0, 0};
  for (int i = 0; i < 20; ++i) model.add(std::vector<double>{0.0, 0.0, -1.0, -1.0}, 0.0, next, 0.0);
  model.update_alpha();
  ActionSearch search(kShape, 20, 32);
  Rng rng(41);
  std::vector<double> u(2);
  const double ratio = search.optimistic(model, std::vector<double>{0.0, 0.0}, 1.0, rng, u);
  EXPECT_GT(std::hypot(u[0] + 1, u[1] + 1), 1.5) << u[0] << ", " << u[1];
  EXPECT_GT(ratio, 0.5);
  EXPECT_LE(ratio, 1.0);
}

TEST(ActionSearch, OptimismReportsTheModelsSigmaOverThePriors) {
  // The ratio optimistic() returns is the model's posterior sd over the prior sd at the action it
  // picks: both with the local scale (kH's 1.7) that the model uses.
  const TransitionModel model = filled_model(30, 30, 43);
  ActionSearch search(kShape, 30, 32);
  Rng rng(44), explore(45);
  for (int t = 0; t < 5; ++t) {
    const auto s = random_point(rng, 2);
    std::vector<double> u(2);
    const double ratio = search.optimistic(model, s, 1.0, explore, u);
    const std::vector<double> x = {s[0], s[1], u[0], u[1]};
    const double expected = std::min(1.0, std::sqrt(model.variance(x.data()) / kernel(kShape, kH, x.data(), x.data())));
    EXPECT_NEAR(ratio, expected, 1e-9) << t;
  }
}

TEST(ActionSearch, GridLevels) {
  EXPECT_EQ(grid_levels(32, 1), 32u);
  EXPECT_EQ(grid_levels(32, 2), 5u);
  EXPECT_EQ(grid_levels(32, 3), 3u);
  EXPECT_EQ(grid_levels(4, 2), 2u);
  EXPECT_EQ(grid_levels(4096, 12), 2u);
}

HyperparameterAxes test_axes() {
  return {{0.2, 0.5, 1.0, 2.0}, {0.4, 0.8, 1.6}, {0.0, 0.1, 1.0}, {0.01, 0.1}, {1, 2}, {0.0, 0.5}, {0.5, 1.7, 3.0},
          0.7, 0.0, 0.0};
}

TEST(HyperparameterSearch, LogPosteriorIsTheGaussianLogLikelihood) {
  const TransitionModel model = filled_model(20, 20, 51);
  HyperparameterAxes axes = test_axes();
  Eigen::MatrixXd gram(20, 20);
  Eigen::VectorXd scratch(20);
  const double lp = log_posterior(kShape, axes, kH, model.inputs(), model.targets(), gram, scratch);
  Eigen::MatrixXd a(20, 20);
  for (int i = 0; i < 20; ++i) {
    for (int j = 0; j < 20; ++j) a(i, j) = kernel(kShape, kH, model.input(i), model.input(j));
  }
  a.diagonal().array() += kH.noise_variance;
  const Eigen::VectorXd y = model.targets();
  const double direct = -0.5 * y.dot(a.llt().solve(y)) - 0.5 * std::log(a.determinant()) -
                        10 * std::log(2 * std::numbers::pi);
  EXPECT_NEAR(lp, direct, 1e-8);
  axes.state_length_prior_width = 0.5;
  const double with_prior = log_posterior(kShape, axes, kH, model.inputs(), model.targets(), gram, scratch);
  const double g = std::log(0.5 / 0.7) / 0.5;
  EXPECT_NEAR(with_prior, direct - 0.5 * g * g, 1e-8);
  // The local scale's prior: log-normal of median 1.
  axes.local_scale_prior_width = 0.8;
  const double with_both = log_posterior(kShape, axes, kH, model.inputs(), model.targets(), gram, scratch);
  const double gs = std::log(1.7) / 0.8;
  EXPECT_NEAR(with_both, direct - 0.5 * g * g - 0.5 * gs * gs, 1e-8);
  // Per-point noise scales (credit groups) multiply each point's noise.
  axes = test_axes();
  Eigen::VectorXd scales(20);
  for (int i = 0; i < 20; ++i) scales(i) = 1.0 + (i % 5) * 3.0;
  const double scaled = log_posterior(kShape, axes, kH, model.inputs(), model.targets(), gram, scratch, scales);
  a.diagonal() += kH.noise_variance * (scales.array() - 1.0).matrix();
  const double scaled_direct = -0.5 * y.dot(a.llt().solve(y)) - 0.5 * std::log(a.determinant()) -
                               10 * std::log(2 * std::numbers::pi);
  EXPECT_NEAR(scaled, scaled_direct, 1e-8);
}

TEST(HyperparameterSearch, StartsAtTheLocalScaleNearestOne) {
  HyperparameterAxes axes = test_axes();
  EXPECT_EQ(axes.start()[kLocalScaleAxis], 1u);  // 1.7 of {0.5, 1.7, 3}
  axes.local_scales = {0.1, 0.3, 1.0, 3.0};
  EXPECT_EQ(axes.start()[kLocalScaleAxis], 2u);
  axes.local_scales = {0.5, 2.0};  // a tie in log scale: the first
  EXPECT_EQ(axes.start()[kLocalScaleAxis], 0u);
  axes.local_scales = {4.0};
  EXPECT_EQ(axes.start()[kLocalScaleAxis], 0u);
}

TEST(HyperparameterSearch, TheLocalScaleFollowsTheTargetsScale) {
  // The same inputs with targets ten times smaller: the search ends at a smaller local scale (the
  // marginal likelihood's amplitude); with a narrow prior it stays at 1.
  HyperparameterAxes axes = test_axes();
  axes.local_scales = {0.01, 0.1, 1.0};
  axes.noise_variances = {0.0001};
  const TransitionModel model = filled_model(30, 30, 63);
  TransitionModel small(kShape, 30, kH);
  for (std::size_t i = 0; i < model.size(); ++i) {
    const double* x = model.input(i);
    const double target = 0.1 * model.targets()(static_cast<Eigen::Index>(i));
    small.add(std::vector<double>(x, x + 4), 0.0, std::vector<double>{0.0, 0.0}, target);
  }
  small.update_alpha();
  const auto settle = [](HyperparameterSearch& search, const TransitionModel& m) {
    for (int i = 0; i < 40; ++i) search.step(m);
    return search.current().local_scale;
  };
  HyperparameterSearch full(kShape, axes, 30), shrunk(kShape, axes, 30);
  const double at_full = settle(full, model), at_small = settle(shrunk, small);
  EXPECT_LT(at_small, at_full);
  EXPECT_LE(at_small, 0.1);
  axes.local_scale_prior_width = 0.05;
  HyperparameterSearch narrow(kShape, axes, 30);
  EXPECT_EQ(settle(narrow, small), 1.0);
}

TEST(HyperparameterSearch, ClimbsToTheBestGridPoint) {
  // A small memory (one sweep per step): repeated steps on fixed data end at a grid point no
  // neighbour beats, and on this smooth problem that is the brute-force optimum.
  const TransitionModel model = filled_model(30, 30, 61);
  HyperparameterSearch search(kShape, test_axes(), 30);
  for (int i = 0; i < 30; ++i) search.step(model);
  Eigen::MatrixXd gram(30, 30);
  Eigen::VectorXd scratch(30);
  const HyperparameterAxes axes = test_axes();
  double best = -1e300;
  GridIndex best_index{};
  for (std::size_t a = 0; a < 4; ++a) {
    for (std::size_t b = 0; b < 3; ++b) {
      for (std::size_t c = 0; c < 3; ++c) {
        for (std::size_t d = 0; d < 2; ++d) {
          for (std::size_t e = 0; e < 2; ++e) {
            for (std::size_t f = 0; f < 2; ++f) {
              for (std::size_t g = 0; g < 3; ++g) {
                const GridIndex index{a, b, c, d, e, f, g};
                const double lp =
                    log_posterior(kShape, axes, axes.at(index), model.inputs(), model.targets(), gram, scratch);
                if (lp > best) {
                  best = lp;
                  best_index = index;
                }
              }
            }
          }
        }
      }
    }
  }
  const double found =
      log_posterior(kShape, axes, search.current(), model.inputs(), model.targets(), gram, scratch);
  EXPECT_GE(found, best - 1e-9 - 0.02 * std::abs(best)) << "found a local optimum far below the best";
  EXPECT_EQ(search.step(model), false) << "a further step must not move";
}

TEST(HyperparameterSearch, ALargeMemoryScoresOneCandidatePerStep) {
  const TransitionModel model = filled_model(60, 60, 71);
  HyperparameterSearch search(kShape, test_axes(), 60);
  ASSERT_TRUE(search.step(model) == false);
  const std::size_t candidates = search.sweep().candidates.size();
  ASSERT_GT(candidates, 2u);
  EXPECT_EQ(search.sweep().scores.size(), 1u);
  EXPECT_EQ(search.sweep().points, 60u);
  for (std::size_t i = 2; i < candidates; ++i) {
    search.step(model);
    EXPECT_EQ(search.sweep().scores.size(), i);
  }
  search.step(model);  // the last candidate: the sweep ends
  EXPECT_TRUE(search.sweep().candidates.empty());
}

TEST(HyperparameterSearch, ASweepScoresEveryValueOfTheStructureAxis) {
  // The shared action weight is a structure, not a scale: one sweep can jump across its grid.
  const TransitionModel model = filled_model(60, 60, 81);
  HyperparameterAxes axes = test_axes();
  axes.shared_weights = {0.0, 0.1, 0.3, 1.0, 3.0};
  HyperparameterSearch search(kShape, axes, 60);
  search.step(model);  // begins the sweep at the start: the lower middle, 0.3
  ASSERT_EQ(search.centre()[kSharedWeightAxis], 2u);
  std::vector<bool> seen(5, false);
  for (const GridIndex& c : search.sweep().candidates) {
    bool only_structure_moved = true;
    for (std::size_t axis = 0; axis < kAxes; ++axis) {
      if (axis != kSharedWeightAxis && c[axis] != search.centre()[axis]) only_structure_moved = false;
    }
    if (only_structure_moved) seen[c[kSharedWeightAxis]] = true;
  }
  for (std::size_t i = 0; i < 5; ++i) EXPECT_TRUE(seen[i]) << "shared weight " << axes.shared_weights[i];
  // Each smooth axis contributes at most its two neighbours.
  EXPECT_LE(search.sweep().candidates.size(), 1 + 2 * (kAxes - kStructureAxes) + 4);
}

TEST(TransitionModel, LogLikelihoodMatchesTheDenseFormula) {
  const TransitionModel model = filled_model(20, 20, 53);
  Eigen::MatrixXd a(20, 20);
  for (int i = 0; i < 20; ++i) {
    for (int j = 0; j < 20; ++j) a(i, j) = kernel(kShape, kH, model.input(i), model.input(j));
  }
  a.diagonal().array() += kH.noise_variance + model.jitter();
  const Eigen::VectorXd y = model.targets();
  const double direct = -0.5 * y.dot(a.llt().solve(y)) - 0.5 * std::log(a.determinant()) -
                        10 * std::log(2 * std::numbers::pi);
  EXPECT_NEAR(model.log_likelihood(), direct, 1e-8);
  EXPECT_EQ(TransitionModel(kShape, 4, kH).log_likelihood(), 0.0);
}

// ln N(y; 0, t 1 1^T + noise I), densely.
double dense_constant_log_likelihood(const Eigen::VectorXd& y, double t, double noise) {
  const auto n = y.size();
  Eigen::MatrixXd a = Eigen::MatrixXd::Constant(n, n, t);
  a.diagonal().array() += noise;
  return -0.5 * y.dot(a.llt().solve(y)) - 0.5 * std::log(a.determinant()) -
         0.5 * static_cast<double>(n) * std::log(2 * std::numbers::pi);
}

TEST(HyperparameterSearch, ConstantLogLikelihoodIsTheDenseOneAtItsBestConstantVariance) {
  Rng rng(57);
  for (const double offset : {0.0, 0.4, -1.0}) {
    Eigen::VectorXd y(12);
    for (Eigen::Index i = 0; i < y.size(); ++i) y(i) = offset + 0.2 * rng.uniform(-1, 1);
    const double noise = 0.03;
    const double n = 12, sum = y.sum();
    const double t = std::max(0.0, (sum * sum / n - noise) / n);
    const double closed = constant_log_likelihood(y, noise);
    EXPECT_NEAR(closed, dense_constant_log_likelihood(y, t, noise), 1e-9) << "offset " << offset;
    // t is the maximiser over the constant's prior variance.
    for (const double other : {0.0, 0.5 * t, 2 * t + 0.01, 1.0, 10.0}) {
      EXPECT_LE(dense_constant_log_likelihood(y, other, noise), closed + 1e-9) << "t " << other;
    }
  }
  EXPECT_EQ(constant_log_likelihood(Eigen::VectorXd(0), 0.1), 0.0);
}

TEST(HyperparameterSearch, TargetsShowVariationOnlyWhenTheModelBeatsAConstant) {
  // Targets from a smooth function of the inputs: the model explains them, a constant does not.
  EXPECT_TRUE(targets_show_variation(filled_model(30, 30, 59)));
  // The same inputs, every target -1 (every action punished): a constant explains them as well.
  TransitionModel flat(kShape, 30, kH);
  Rng rng(59);
  for (int i = 0; i < 30; ++i) flat.add(random_point(rng, 4), -1.0, random_point(rng, 2), -1.0);
  flat.update_alpha();
  EXPECT_FALSE(targets_show_variation(flat));
  TransitionModel one(kShape, 4, kH);
  one.add(random_point(rng, 4), 0.5, random_point(rng, 2), 0.5);
  one.update_alpha();
  EXPECT_FALSE(targets_show_variation(one)) << "one point shows no variation";
}

TEST(HyperparameterSearch, AHeldActionLengthIsNeverACandidate) {
  const TransitionModel model = filled_model(60, 60, 63);
  HyperparameterSearch search(kShape, test_axes(), 60);
  const std::size_t start = search.centre()[kActionLengthAxis];
  for (int i = 0; i < 200; ++i) {
    search.step(model, true);
    for (const GridIndex& c : search.sweep().candidates) ASSERT_EQ(c[kActionLengthAxis], start);
    ASSERT_EQ(search.centre()[kActionLengthAxis], start);
  }
  // Not held, the same data move it (they favour another action length-scale).
  HyperparameterSearch free(kShape, test_axes(), 60);
  for (int i = 0; i < 200; ++i) free.step(model, false);
  EXPECT_NE(free.centre()[kActionLengthAxis], start);
}

}  // namespace
}  // namespace fido::rl::kernel
