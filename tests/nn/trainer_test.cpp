// Trainer: each kind minimises a convex quadratic; single steps match hand computations of the
// published update rules; `applied` reports the change exactly; reshape() keeps the state aligned
// with the parameters; TrainerConfig::validate() names every bad field.
#include "fido/nn/trainer.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "fido/nn/network.h"
#include "fido/rng.h"
#include "scalar_tolerance.h"

namespace fido::nn {
namespace {

using fido::testing::near_tolerance;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

void fill_random(Parameters& p, Rng& rng, double lo, double hi) {
  for (auto& w : p.weights) {
    for (Eigen::Index i = 0; i < w.size(); ++i) w.data()[i] = rng.uniform(lo, hi);
  }
  for (auto& b : p.biases) {
    for (Eigen::Index i = 0; i < b.size(); ++i) b[i] = rng.uniform(lo, hi);
  }
}

// L(θ) = ½ Σ c_i (θ_i - t_i)², a convex quadratic over a small network's parameters.
struct Quadratic {
  Parameters target;
  Parameters curvature;

  double loss(const Parameters& theta) const {
    double total = 0;
    for (std::size_t l = 0; l < theta.layer_count(); ++l) {
      total += 0.5 * (curvature.weights[l].array() *
                      (theta.weights[l] - target.weights[l]).array().square())
                         .sum();
      total += 0.5 *
               (curvature.biases[l].array() * (theta.biases[l] - target.biases[l]).array().square())
                   .sum();
    }
    return total;
  }

  void gradient(const Parameters& theta, Parameters& g) const {
    g.zeros_like(theta);
    for (std::size_t l = 0; l < theta.layer_count(); ++l) {
      g.weights[l] =
          (curvature.weights[l].array() * (theta.weights[l] - target.weights[l]).array()).matrix();
      g.biases[l] =
          (curvature.biases[l].array() * (theta.biases[l] - target.biases[l]).array()).matrix();
    }
  }
};

struct ConvergenceCase {
  const char* name;
  TrainerConfig config;
  int steps;
};

TrainerConfig make_config(TrainerKind kind, double learning_rate, double momentum = 0.0) {
  TrainerConfig c;
  c.kind = kind;
  c.learning_rate = learning_rate;
  c.momentum = momentum;
  return c;
}

class TrainerConvergence : public ::testing::TestWithParam<ConvergenceCase> {};

TEST_P(TrainerConvergence, MinimisesAConvexQuadraticForEverySeed) {
  const ConvergenceCase& test_case = GetParam();
  constexpr int kSeeds = 20;
  int converged = 0;
  for (int seed = 0; seed < kSeeds; ++seed) {
    Rng rng(static_cast<std::uint64_t>(1000 + seed));
    NetworkShape shape;
    shape.inputs = 2;
    shape.hidden = {3};
    shape.outputs = 1;
    Network net(shape, rng);
    Quadratic q;
    q.target.zeros_like(net.parameters());
    q.curvature.zeros_like(net.parameters());
    fill_random(q.target, rng, -2, 2);
    fill_random(q.curvature, rng, 0.5, 2);

    Parameters& theta = net.parameters();
    const double initial = q.loss(theta);
    Trainer trainer(test_case.config);
    Parameters g;
    for (int step = 0; step < test_case.steps; ++step) {
      q.gradient(theta, g);
      trainer.step(theta, g);
    }
    const double final_loss = q.loss(theta);
    EXPECT_LT(final_loss, initial) << "seed " << seed;
    if (final_loss < 1e-4 * initial) ++converged;
  }
  EXPECT_EQ(converged, kSeeds);
}

INSTANTIATE_TEST_SUITE_P(
    AllKinds, TrainerConvergence,
    ::testing::Values(ConvergenceCase{"sgd", make_config(TrainerKind::sgd, 0.1), 300},
                      ConvergenceCase{"sgd_momentum", make_config(TrainerKind::sgd, 0.05, 0.9),
                                      300},
                      ConvergenceCase{"adadelta", make_config(TrainerKind::adadelta, 1.0), 2000},
                      ConvergenceCase{"adam", make_config(TrainerKind::adam, 0.02), 800}),
    [](const ::testing::TestParamInfo<ConvergenceCase>& param_info) {
      return std::string(param_info.param.name);
    });

// A one-layer 1 x 2 model: three scalars, enough to follow by hand.
Parameters tiny(double w0, double w1, double b) {
  Parameters p;
  p.weights = {Matrix(1, 2)};
  p.weights[0] << w0, w1;
  p.biases = {Vector::Constant(1, b)};
  return p;
}

// Zeiler 2012, Algorithm 1, for one scalar: accumulate E[g²], step by -RMS[Δx]/RMS[g]·g with the
// *previous* E[Δx²], then accumulate E[Δx²].
struct ZeilerScalar {
  double x, eg2 = 0, edx2 = 0;
  void step(double g, double rho, double eps, double multiplier) {
    eg2 = rho * eg2 + (1 - rho) * g * g;
    const double dx = -multiplier * std::sqrt(edx2 + eps) / std::sqrt(eg2 + eps) * g;
    edx2 = rho * edx2 + (1 - rho) * dx * dx;
    x += dx;
  }
};

TEST(Trainer, AdadeltaStepsMatchZeilersRuleByHand) {
  TrainerConfig config;
  config.kind = TrainerKind::adadelta;
  config.rho = 0.9;
  config.epsilon = 1e-4;
  config.learning_rate = 1.0;
  Trainer trainer(config);

  Parameters params = tiny(0.5, -1.0, 0.25);
  const double gradients[3][3] = {{0.2, -3.0, 1.0}, {0.1, 0.5, -2.0}, {-0.4, 0.0, 4.0}};
  ZeilerScalar expected[3] = {{0.5}, {-1.0}, {0.25}};

  // First step written out in full for the first weight: E[g²] = 0.1·0.04 = 0.004,
  // Δx = -sqrt(1e-4) / sqrt(0.004 + 1e-4) · 0.2, E[Δx²] = 0.1 Δx².
  {
    Parameters g = tiny(gradients[0][0], gradients[0][1], gradients[0][2]);
    trainer.step(params, g);
    const double dx = -std::sqrt(1e-4) / std::sqrt(0.0041) * 0.2;
    EXPECT_NEAR(trainer.first_state().weights[0](0, 0), 0.004,
                near_tolerance(0.004, 1e-15));
    EXPECT_NEAR(params.weights[0](0, 0), 0.5 + dx,
                near_tolerance(0.5 + dx, 1e-15));
    EXPECT_NEAR(trainer.second_state().weights[0](0, 0), 0.1 * dx * dx,
                near_tolerance(0.1 * dx * dx, 1e-15));
    for (int i = 0; i < 3; ++i) expected[i].step(gradients[0][i], 0.9, 1e-4, 1.0);
  }
  for (int s = 1; s < 3; ++s) {
    Parameters g = tiny(gradients[s][0], gradients[s][1], gradients[s][2]);
    trainer.step(params, g);
    for (int i = 0; i < 3; ++i) expected[i].step(gradients[s][i], 0.9, 1e-4, 1.0);
  }
  const Scalar got[3] = {params.weights[0](0, 0), params.weights[0](0, 1), params.biases[0][0]};
  const Scalar eg2[3] = {trainer.first_state().weights[0](0, 0),
                         trainer.first_state().weights[0](0, 1),
                         trainer.first_state().biases[0][0]};
  const Scalar edx2[3] = {trainer.second_state().weights[0](0, 0),
                          trainer.second_state().weights[0](0, 1),
                          trainer.second_state().biases[0][0]};
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(got[i], expected[i].x, near_tolerance(expected[i].x, 1e-14))
        << "parameter " << i;
    EXPECT_NEAR(eg2[i], expected[i].eg2, near_tolerance(expected[i].eg2, 1e-14))
        << "parameter " << i;
    EXPECT_NEAR(edx2[i], expected[i].edx2,
                near_tolerance(expected[i].edx2, 1e-16))
        << "parameter " << i;
  }
  EXPECT_EQ(trainer.steps(), 3u);
}

TEST(Trainer, AdadeltaLearningRateMultipliesTheStep) {
  TrainerConfig config;
  config.kind = TrainerKind::adadelta;
  config.learning_rate = 0.5;
  Trainer trainer(config);
  Parameters params = tiny(0, 0, 0);
  const Parameters g = tiny(1.0, -2.0, 0.5);
  ZeilerScalar expected[3] = {{0}, {0}, {0}};
  const double gv[3] = {1.0, -2.0, 0.5};
  for (int s = 0; s < 4; ++s) {
    trainer.step(params, g);
    for (int i = 0; i < 3; ++i) expected[i].step(gv[i], config.rho, config.epsilon, 0.5);
  }
  EXPECT_NEAR(params.weights[0](0, 0), expected[0].x,
              near_tolerance(expected[0].x, 1e-15));
  EXPECT_NEAR(params.weights[0](0, 1), expected[1].x,
              near_tolerance(expected[1].x, 1e-15));
  EXPECT_NEAR(params.biases[0][0], expected[2].x,
              near_tolerance(expected[2].x, 1e-15));
}

TEST(Trainer, SgdWithMomentumFollowsTheVelocityRule) {
  Trainer trainer(make_config(TrainerKind::sgd, 0.1, 0.5));
  Parameters params = tiny(1.0, 2.0, 3.0);
  trainer.step(params, tiny(1.0, -1.0, 2.0));
  // v1 = -0.1 g1
  EXPECT_NEAR(params.weights[0](0, 0), 1.0 - 0.1,
              near_tolerance(1.0 - 0.1, 1e-15));
  EXPECT_NEAR(params.weights[0](0, 1), 2.0 + 0.1,
              near_tolerance(2.0 + 0.1, 1e-15));
  EXPECT_NEAR(params.biases[0][0], 3.0 - 0.2, near_tolerance(3.0 - 0.2, 1e-15));
  trainer.step(params, tiny(0.0, 4.0, -2.0));
  // v2 = 0.5 v1 - 0.1 g2
  EXPECT_NEAR(params.weights[0](0, 0), 1.0 - 0.1 - 0.05,
              near_tolerance(1.0 - 0.1 - 0.05, 1e-15));
  EXPECT_NEAR(params.weights[0](0, 1), 2.0 + 0.1 + 0.05 - 0.4,
              near_tolerance(2.0 + 0.1 + 0.05 - 0.4, 1e-15));
  EXPECT_NEAR(params.biases[0][0], 3.0 - 0.2 - 0.1 + 0.2,
              near_tolerance(3.0 - 0.2 - 0.1 + 0.2, 1e-15));
  EXPECT_NEAR(trainer.first_state().weights[0](0, 1), 0.05 - 0.4,
              near_tolerance(0.05 - 0.4, 1e-15));
}

TEST(Trainer, AdamFollowsKingmaAndBa) {
  TrainerConfig config = make_config(TrainerKind::adam, 0.01);
  config.beta1 = 0.9;
  config.beta2 = 0.99;
  config.epsilon = 1e-8;
  Trainer trainer(config);
  Parameters params = tiny(0, 0, 0);
  const double g1[3] = {3.0, -0.5, 0.0};
  const double g2[3] = {1.0, 0.5, 2.0};
  trainer.step(params, tiny(g1[0], g1[1], g1[2]));
  trainer.step(params, tiny(g2[0], g2[1], g2[2]));
  const Scalar got[3] = {params.weights[0](0, 0), params.weights[0](0, 1), params.biases[0][0]};
  for (int i = 0; i < 3; ++i) {
    double m = 0, v = 0, x = 0;
    const double gs[2] = {g1[i], g2[i]};
    for (int t = 1; t <= 2; ++t) {
      m = 0.9 * m + 0.1 * gs[t - 1];
      v = 0.99 * v + 0.01 * gs[t - 1] * gs[t - 1];
      const double m_hat = m / (1 - std::pow(0.9, t));
      const double v_hat = v / (1 - std::pow(0.99, t));
      x -= 0.01 * m_hat / (std::sqrt(v_hat) + 1e-8);
    }
    EXPECT_NEAR(got[i], x, near_tolerance(x, 1e-15)) << "parameter " << i;
  }
  // The first bias-corrected step is -lr·sign(g) for any g far above epsilon.
  Trainer fresh(config);
  Parameters p = tiny(0, 0, 0);
  fresh.step(p, tiny(123.0, -1e-3, 0.0));
  EXPECT_NEAR(p.weights[0](0, 0), -0.01, near_tolerance(-0.01, 1e-9));
  EXPECT_NEAR(p.weights[0](0, 1), 0.01, near_tolerance(0.01, 1e-6));
  EXPECT_EQ(p.biases[0][0], 0.0);
  EXPECT_EQ(fresh.steps(), 1u);
}

class TrainerByKind : public ::testing::TestWithParam<TrainerKind> {};

TEST_P(TrainerByKind, AppliedIsExactlyTheChangeMadeToParams) {
  TrainerConfig config;
  config.kind = GetParam();
  config.learning_rate = 0.1;
  config.momentum = config.kind == TrainerKind::sgd ? 0.9 : 0.0;
  Trainer trainer(config);
  Rng rng(21);
  NetworkShape shape;
  shape.inputs = 3;
  shape.hidden = {4, 2};
  shape.outputs = 2;
  Network net(shape, rng);
  Parameters& params = net.parameters();
  Parameters gradient;
  gradient.zeros_like(params);
  Parameters applied;  // empty: the trainer sizes it
  for (int step = 0; step < 5; ++step) {
    fill_random(gradient, rng, -1, 1);
    const Parameters before = params;
    trainer.step(params, gradient, &applied);
    ASSERT_TRUE(applied.same_shape(params));
    bool any_change = false;
    for (std::size_t l = 0; l < params.layer_count(); ++l) {
      EXPECT_EQ(params.weights[l], (before.weights[l] + applied.weights[l]).eval())
          << "layer " << l;
      EXPECT_EQ(params.biases[l], (before.biases[l] + applied.biases[l]).eval()) << "layer " << l;
      any_change = any_change || !applied.weights[l].isZero(0.0);
    }
    EXPECT_TRUE(any_change);
  }
}

TEST_P(TrainerByKind, ReshapeKeepsStateAlignedAfterInsertingANeuron) {
  TrainerConfig config;
  config.kind = GetParam();
  config.learning_rate = 0.05;
  config.momentum = config.kind == TrainerKind::sgd ? 0.5 : 0.0;
  Rng rng(31);
  NetworkShape shape;
  shape.inputs = 2;
  shape.hidden = {3, 2};
  shape.outputs = 2;
  Network net(shape, rng);

  // Two trainers see the same history; then one of them, with its parameters, gets a new neuron.
  Trainer plain(config), edited(config);
  Parameters p_plain = net.parameters(), p_edited = net.parameters();
  Parameters g;
  g.zeros_like(p_plain);
  for (int step = 0; step < 4; ++step) {
    fill_random(g, rng, -1, 1);
    plain.step(p_plain, g);
    edited.step(p_edited, g);
  }
  const Parameters first_before = edited.first_state();
  const Parameters second_before = edited.second_state();

  constexpr std::size_t kLayer = 0, kIndex = 1;
  auto edit = [](Parameters& p) { insert_hidden_neuron(p, kLayer, kIndex); };
  edit(p_edited);
  edited.reshape(edit);
  ASSERT_TRUE(edited.first_state().same_shape(p_edited));
  ASSERT_TRUE(edited.second_state().same_shape(p_edited));
  EXPECT_TRUE(edited.first_state().weights[kLayer].row(kIndex).isZero(0.0));
  EXPECT_TRUE(edited.first_state().weights[kLayer + 1].col(kIndex).isZero(0.0));
  EXPECT_EQ(edited.first_state().weights[kLayer].row(kIndex + 1),
            first_before.weights[kLayer].row(kIndex));
  EXPECT_EQ(edited.second_state().weights[kLayer + 1].col(kIndex + 1),
            second_before.weights[kLayer + 1].col(kIndex));

  // One more step with the same gradient (zero for the new neuron): with the neuron taken out
  // again, both trainers made the same move on every old parameter.
  fill_random(g, rng, -1, 1);
  Parameters g_edited = g;
  edit(g_edited);
  plain.step(p_plain, g);
  edited.step(p_edited, g_edited);
  erase_hidden_neuron(p_edited, kLayer, kIndex);
  ASSERT_TRUE(p_edited.same_shape(p_plain));
  for (std::size_t l = 0; l < p_plain.layer_count(); ++l) {
    EXPECT_EQ(p_edited.weights[l], p_plain.weights[l]) << "layer " << l;
    EXPECT_EQ(p_edited.biases[l], p_plain.biases[l]) << "layer " << l;
  }
  auto edited_first = edited.first_state();
  erase_hidden_neuron(edited_first, kLayer, kIndex);
  for (std::size_t l = 0; l < p_plain.layer_count(); ++l) {
    EXPECT_EQ(edited_first.weights[l], plain.first_state().weights[l]) << "layer " << l;
  }
}

TEST_P(TrainerByKind, ReshapeBeforeTheFirstStepIsHarmless) {
  TrainerConfig config;
  config.kind = GetParam();
  Trainer trainer(config);
  trainer.reshape([](Parameters& p) { insert_hidden_neuron(p, 0, 0); });
  Parameters params = tiny(1, 2, 3);
  trainer.step(params, tiny(0.1, 0.2, 0.3));
  EXPECT_TRUE(trainer.first_state().same_shape(params));
}

TEST_P(TrainerByKind, ResetForgetsTheHistory) {
  TrainerConfig config;
  config.kind = GetParam();
  config.momentum = config.kind == TrainerKind::sgd ? 0.9 : 0.0;
  Trainer fresh(config), reused(config);
  Parameters a = tiny(1, 2, 3), b = tiny(1, 2, 3);
  for (int s = 0; s < 3; ++s) reused.step(b, tiny(0.5, -0.5, 1.0));
  reused.reset();
  EXPECT_EQ(reused.steps(), 0u);
  b = tiny(1, 2, 3);
  fresh.step(a, tiny(0.3, 0.7, -0.2));
  reused.step(b, tiny(0.3, 0.7, -0.2));
  EXPECT_EQ(a.weights[0], b.weights[0]);
  EXPECT_EQ(a.biases[0], b.biases[0]);
  EXPECT_EQ(reused.config().kind, GetParam());
}

INSTANTIATE_TEST_SUITE_P(AllKinds, TrainerByKind,
                         ::testing::Values(TrainerKind::sgd, TrainerKind::adadelta,
                                           TrainerKind::adam),
                         [](const ::testing::TestParamInfo<TrainerKind>& param_info) {
                           switch (param_info.param) {
                             case TrainerKind::sgd:
                               return std::string("sgd");
                             case TrainerKind::adadelta:
                               return std::string("adadelta");
                             case TrainerKind::adam:
                               return std::string("adam");
                           }
                           return std::string("unknown");
                         });

// --- Config validation ---------------------------------------------------------------------------

struct BadField {
  const char* field;
  void (*set)(TrainerConfig&, double);
  std::vector<double> bad;
  std::vector<double> good;
};

TEST(TrainerConfig, DefaultsAreValid) {
  EXPECT_NO_THROW(TrainerConfig{}.validate());
  EXPECT_NO_THROW(Trainer{TrainerConfig{}});
}

TEST(TrainerConfig, ValidateRejectsEachBadFieldByName) {
  const BadField fields[] = {
      {"learning_rate",
       [](TrainerConfig& c, double v) { c.learning_rate = v; },
       {0.0, -0.1, kNaN, kInf},
       {1e-9, 3.0}},
      {"momentum",
       [](TrainerConfig& c, double v) { c.momentum = v; },
       {-0.01, 1.0, 1.5, kNaN, kInf},
       {0.0, 0.99}},
      {"rho", [](TrainerConfig& c, double v) { c.rho = v; }, {0.0, 1.0, -0.5, kNaN}, {0.5, 0.999}},
      {"epsilon",
       [](TrainerConfig& c, double v) { c.epsilon = v; },
       {0.0, -1e-8, kNaN, kInf},
       {1e-12, 1.0}},
      {"beta1", [](TrainerConfig& c, double v) { c.beta1 = v; }, {-0.1, 1.0, kNaN}, {0.0, 0.5}},
      {"beta2",
       [](TrainerConfig& c, double v) { c.beta2 = v; },
       {-0.1, 1.0, kNaN, -kInf},
       {0.0, 0.9999}},
  };
  for (const BadField& f : fields) {
    for (double v : f.bad) {
      TrainerConfig c;
      f.set(c, v);
      try {
        c.validate();
        ADD_FAILURE() << f.field << " = " << v << " was accepted";
      } catch (const std::invalid_argument& e) {
        EXPECT_NE(std::string(e.what()).find(f.field), std::string::npos)
            << "message '" << e.what() << "' does not name " << f.field;
      }
      EXPECT_THROW(Trainer{c}, std::invalid_argument) << f.field << " = " << v;
    }
    for (double v : f.good) {
      TrainerConfig c;
      f.set(c, v);
      EXPECT_NO_THROW(c.validate()) << f.field << " = " << v;
    }
  }
}

TEST(TrainerConfig, ValidateNamesTheBadValue) {
  TrainerConfig c;
  c.momentum = 1.5;
  try {
    c.validate();
    FAIL() << "momentum = 1.5 was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("1.5"), std::string::npos) << e.what();
  }
}

TEST(TrainerConfig, ValidateRejectsAnUnknownKind) {
  TrainerConfig c;
  c.kind = static_cast<TrainerKind>(7);
  try {
    c.validate();
    FAIL() << "kind 7 was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("kind"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace fido::nn
