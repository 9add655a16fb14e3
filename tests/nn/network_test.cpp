// Network: forward shapes and values, a finite-difference check of backward() for every activation
// and depth, seeded initialisation, and the shape edits the architecture search relies on.
#include "fido/nn/network.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstddef>
#include <stdexcept>
#include <string>
#include <tuple>
#include <vector>

#include "scalar_tolerance.h"

namespace fido::nn {
namespace {

using fido::testing::actual_step;
using fido::testing::by_scalar;
using fido::testing::kFiniteDifferenceStep;

Vector random_vector(Rng& rng, Eigen::Index n, double lo = -1.0, double hi = 1.0) {
  Vector v(n);
  for (Eigen::Index i = 0; i < n; ++i)
    v[i] = static_cast<Scalar>(rng.uniform(lo, hi));
  return v;
}

// Gives every weight and bias a random value, so that zero biases cannot hide a bias bug.
void randomise(Parameters& p, Rng& rng, double scale = 1.0) {
  for (auto& w : p.weights) {
    for (Eigen::Index i = 0; i < w.size(); ++i)
      w.data()[i] = static_cast<Scalar>(rng.uniform(-scale, scale));
  }
  for (auto& b : p.biases) b = random_vector(rng, b.size(), -scale, scale);
}

Scalar apply(Activation a, Scalar z) {
  switch (a) {
    case Activation::sigmoid:
      return Scalar{1} / (Scalar{1} + std::exp(-z));
    case Activation::tanh:
      return std::tanh(z);
    case Activation::relu:
      return z > 0 ? z : 0;
    case Activation::linear:
      return z;
  }
  return z;
}

// An independent forward pass, written with plain loops, that also reports the smallest |z| of
// any pre-activation (how close the input is to a ReLU kink).
Vector reference_forward(const Network& net, const Vector& input, double* min_abs_pre = nullptr) {
  const Parameters& p = net.parameters();
  Vector a = input;
  double smallest = INFINITY;
  for (std::size_t l = 0; l < p.layer_count(); ++l) {
    const bool last = l + 1 == p.layer_count();
    Vector next(p.weights[l].rows());
    for (Eigen::Index i = 0; i < p.weights[l].rows(); ++i) {
      Scalar z = p.biases[l][i];
      for (Eigen::Index j = 0; j < p.weights[l].cols(); ++j) z += p.weights[l](i, j) * a[j];
      smallest = std::min(smallest, static_cast<double>(std::abs(z)));
      next[i] = apply(last ? net.output_activation() : net.hidden_activation(), z);
    }
    a = next;
  }
  if (min_abs_pre != nullptr) *min_abs_pre = smallest;
  return a;
}

double half_squared_error(const Network& net, const Vector& input, const Vector& target) {
  Network::Workspace ws;
  return 0.5 * (net.forward(input, ws) - target).squaredNorm();
}

NetworkShape make_shape(std::size_t inputs, std::vector<std::size_t> hidden, std::size_t outputs,
                        Activation hidden_activation = Activation::tanh,
                        Activation output_activation = Activation::linear) {
  NetworkShape s;
  s.inputs = inputs;
  s.hidden = std::move(hidden);
  s.outputs = outputs;
  s.hidden_activation = hidden_activation;
  s.output_activation = output_activation;
  return s;
}

void expect_same_parameters(const Parameters& a, const Parameters& b) {
  ASSERT_TRUE(a.same_shape(b));
  for (std::size_t l = 0; l < a.layer_count(); ++l) {
    EXPECT_EQ(a.weights[l], b.weights[l]) << "layer " << l;
    EXPECT_EQ(a.biases[l], b.biases[l]) << "layer " << l;
  }
}

// --- Gradient check ------------------------------------------------------------------------------

using GradientCase = std::tuple<Activation, Activation, std::vector<std::size_t>>;

class NetworkGradient : public ::testing::TestWithParam<GradientCase> {};

TEST_P(NetworkGradient, BackwardMatchesCentralDifferences) {
  const auto& [hidden_activation, output_activation, hidden] = GetParam();
  Rng rng(1234);
  Network net(make_shape(3, hidden, 2, hidden_activation, output_activation), rng);

  // Pick parameters and an input whose pre-activations all stay clear of the ReLU kink at 0, so
  // that a step of h cannot cross it, and that light up at least one output (a dead ReLU output
  // would make the check vacuous).
  Vector input;
  double margin = 0;
  bool found = false;
  for (int tries = 0; tries < 1000 && !found; ++tries) {
    randomise(net.parameters(), rng);
    input = random_vector(rng, 3);
    const Vector out = reference_forward(net, input, &margin);
    found = margin >= 1e-2 && out.cwiseAbs().maxCoeff() > 0.05;
  }
  ASSERT_TRUE(found) << "no input away from the kinks";
  const Vector target = random_vector(rng, 2);

  Network::Workspace ws;
  const Vector out = net.forward(input, ws);
  Parameters gradient;
  gradient.zeros_like(net.parameters());
  net.backward(ws, out - target, gradient);

  const double h = kFiniteDifferenceStep;
  std::size_t checked = 0;
  double largest = 0;
  auto check = [&](Scalar& param, Scalar analytic, const std::string& where) {
    const Scalar saved = param;
    param = static_cast<Scalar>(saved + h);
    const double up = half_squared_error(net, input, target);
    param = static_cast<Scalar>(saved - h);
    const double down = half_squared_error(net, input, target);
    param = saved;
    const double numeric = (up - down) / actual_step(saved, h);
    EXPECT_NEAR(analytic, numeric,
                by_scalar(1e-7, 2e-4) +
                    by_scalar(1e-6, 1e-2) * std::abs(numeric))
        << where;
    largest = std::max(largest, std::abs(numeric));
    ++checked;
  };
  Parameters& p = net.parameters();
  for (std::size_t l = 0; l < p.layer_count(); ++l) {
    for (Eigen::Index i = 0; i < p.weights[l].rows(); ++i) {
      for (Eigen::Index j = 0; j < p.weights[l].cols(); ++j) {
        check(p.weights[l](i, j), gradient.weights[l](i, j),
              "w[" + std::to_string(l) + "](" + std::to_string(i) + "," + std::to_string(j) + ")");
      }
      check(p.biases[l][i], gradient.biases[l][i],
            "b[" + std::to_string(l) + "][" + std::to_string(i) + "]");
    }
  }
  EXPECT_EQ(checked, p.count());
  EXPECT_GT(largest, 1e-3) << "the loss does not depend on the parameters: the check is vacuous";
}

std::string gradient_case_name(const ::testing::TestParamInfo<GradientCase>& info) {
  const auto& [hidden_activation, output_activation, hidden] = info.param;
  return std::string(to_string(hidden_activation)) + "_" +
         std::string(to_string(output_activation)) + "_" + std::to_string(hidden.size()) + "hidden";
}

constexpr Activation kAllActivations[] = {Activation::sigmoid, Activation::tanh, Activation::relu,
                                          Activation::linear};

INSTANTIATE_TEST_SUITE_P(AllActivationsAndDepths, NetworkGradient,
                         ::testing::Combine(::testing::ValuesIn(kAllActivations),
                                            ::testing::ValuesIn(kAllActivations),
                                            ::testing::Values(std::vector<std::size_t>{},
                                                              std::vector<std::size_t>{4},
                                                              std::vector<std::size_t>{4, 3})),
                         gradient_case_name);

TEST(Network, BackwardAddsIntoTheGradient) {
  Rng rng(5);
  Network net(make_shape(2, {3}, 2), rng);
  randomise(net.parameters(), rng);
  const Vector input = random_vector(rng, 2);
  const Vector out_grad = random_vector(rng, 2);

  Network::Workspace ws;
  net.forward(input, ws);
  Parameters once;
  once.zeros_like(net.parameters());
  net.backward(ws, out_grad, once);

  Parameters offset;
  offset.zeros_like(net.parameters());
  randomise(offset, rng);
  Parameters accumulated = offset;
  net.forward(input, ws);
  net.backward(ws, out_grad, accumulated);
  for (std::size_t l = 0; l < once.layer_count(); ++l) {
    EXPECT_TRUE(accumulated.weights[l].isApprox(
        offset.weights[l] + once.weights[l], by_scalar(1e-14, 1e-5)));
    EXPECT_TRUE(accumulated.biases[l].isApprox(
        offset.biases[l] + once.biases[l], by_scalar(1e-14, 1e-5)));
  }
}

// --- Forward -------------------------------------------------------------------------------------

TEST(Network, ForwardHasTheShapeOfEveryLayer) {
  Rng rng(1);
  Network net(make_shape(5, {7, 3}, 4), rng);
  Network::Workspace ws;
  const Vector& out = net.forward(random_vector(rng, 5), ws);
  EXPECT_EQ(out.size(), 4);
  ASSERT_EQ(ws.activations.size(), 4u);
  EXPECT_EQ(ws.activations[0].size(), 5);
  EXPECT_EQ(ws.activations[1].size(), 7);
  EXPECT_EQ(ws.activations[2].size(), 3);
  EXPECT_EQ(ws.activations[3].size(), 4);
  EXPECT_EQ(net.inputs(), 5u);
  EXPECT_EQ(net.outputs(), 4u);
  EXPECT_EQ(net.hidden_layers(), 2u);
  EXPECT_EQ(net.hidden_width(0), 7u);
  EXPECT_EQ(net.hidden_width(1), 3u);
  EXPECT_EQ(net.hidden_neurons(), 10u);
}

TEST(Network, ForwardMatchesAPlainLoopForEveryActivation) {
  for (Activation hidden : kAllActivations) {
    for (Activation output : kAllActivations) {
      Rng rng(77);
      Network net(make_shape(3, {4, 2}, 3, hidden, output), rng);
      randomise(net.parameters(), rng);
      Network::Workspace ws;
      for (int n = 0; n < 10; ++n) {
        const Vector input = random_vector(rng, 3, -2, 2);
        const Vector expected = reference_forward(net, input);
        EXPECT_TRUE(
            net.forward(input, ws).isApprox(expected, by_scalar(1e-12, 1e-5)))
            << to_string(hidden) << "/" << to_string(output);
      }
    }
  }
}

TEST(Network, ShapeRoundTrips) {
  Rng rng(3);
  const NetworkShape s = make_shape(4, {6, 2, 5}, 3, Activation::sigmoid, Activation::relu);
  const Network net(s, rng);
  const NetworkShape back = net.shape();
  EXPECT_EQ(back.inputs, s.inputs);
  EXPECT_EQ(back.hidden, s.hidden);
  EXPECT_EQ(back.outputs, s.outputs);
  EXPECT_EQ(back.hidden_activation, s.hidden_activation);
  EXPECT_EQ(back.output_activation, s.output_activation);
  EXPECT_EQ(net.hidden_activation(), Activation::sigmoid);
  EXPECT_EQ(net.output_activation(), Activation::relu);
}

// --- Initialisation ------------------------------------------------------------------------------

TEST(Network, SameSeedGivesIdenticalParameters) {
  Rng a(42), b(42);
  const Network first(make_shape(3, {5, 4}, 2), a);
  const Network second(make_shape(3, {5, 4}, 2), b);
  expect_same_parameters(first.parameters(), second.parameters());
}

TEST(Network, DifferentSeedsGiveDifferentWeights) {
  Rng a(42), b(43);
  const Network first(make_shape(3, {5, 4}, 2), a);
  const Network second(make_shape(3, {5, 4}, 2), b);
  for (std::size_t l = 0; l < first.parameters().layer_count(); ++l) {
    EXPECT_NE(first.parameters().weights[l], second.parameters().weights[l]) << "layer " << l;
  }
}

TEST(Network, InitialisationIsGlorotUniformWithZeroBiases) {
  Rng rng(9);
  const Network net(make_shape(6, {10}, 4), rng);
  const Parameters& p = net.parameters();
  for (std::size_t l = 0; l < p.layer_count(); ++l) {
    const double r =
        std::sqrt(6.0 / static_cast<double>(p.weights[l].rows() + p.weights[l].cols()));
    EXPECT_LE(p.weights[l].cwiseAbs().maxCoeff(), r);
    // Spread over the range, not collapsed to a point.
    EXPECT_GT(p.weights[l].maxCoeff(), 0.5 * r);
    EXPECT_LT(p.weights[l].minCoeff(), -0.5 * r);
    EXPECT_TRUE(p.biases[l].isZero(0.0));
  }
}

// --- Shape edits ---------------------------------------------------------------------------------

TEST(Network, AddHiddenNeuronLeavesOutputsUnchanged) {
  for (std::size_t layer = 0; layer < 2; ++layer) {
    Rng rng(11);
    Network net(make_shape(3, {4, 3}, 2, Activation::sigmoid), rng);
    randomise(net.parameters(), rng);
    const Network before = net;

    const std::size_t index = net.add_hidden_neuron(layer, rng);
    EXPECT_EQ(index, before.hidden_width(layer));
    EXPECT_EQ(net.hidden_width(layer), before.hidden_width(layer) + 1);
    EXPECT_EQ(net.hidden_neurons(), before.hidden_neurons() + 1);
    // The new neuron is live (random incoming weights) but silent (zero outgoing weights).
    const auto i = static_cast<Eigen::Index>(index);
    EXPECT_FALSE(net.parameters().weights[layer].row(i).isZero(0.0));
    EXPECT_TRUE(net.parameters().weights[layer + 1].col(i).isZero(0.0));

    Network::Workspace ws_before, ws_after;
    for (int n = 0; n < 200; ++n) {
      const Vector input = random_vector(rng, 3, -3, 3);
      const Vector expected = before.forward(input, ws_before);
      EXPECT_TRUE(net.forward(input, ws_after)
                      .isApprox(expected, by_scalar(1e-13, 1e-5)))
          << "input " << n;
    }
  }
}

TEST(Network, RemoveHiddenNeuronKeepsTheOtherNeuronsWeights) {
  Rng rng(12);
  Network net(make_shape(3, {4, 3}, 2), rng);
  randomise(net.parameters(), rng);
  const Parameters before = net.parameters();

  net.remove_hidden_neuron(0, 1);
  const Parameters& p = net.parameters();
  EXPECT_EQ(net.hidden_width(0), 3u);
  EXPECT_EQ(net.hidden_width(1), 3u);
  const Eigen::Index kept[] = {0, 2, 3};
  for (Eigen::Index n = 0; n < 3; ++n) {
    EXPECT_EQ(p.weights[0].row(n), before.weights[0].row(kept[n]));
    EXPECT_EQ(p.biases[0][n], before.biases[0][kept[n]]);
    EXPECT_EQ(p.weights[1].col(n), before.weights[1].col(kept[n]));
  }
  EXPECT_EQ(p.biases[1], before.biases[1]);
  EXPECT_EQ(p.weights[2], before.weights[2]);
  EXPECT_EQ(p.biases[2], before.biases[2]);
}

TEST(Network, RemovingANeuronOfTheLastHiddenLayerKeepsTheOthers) {
  Rng rng(13);
  Network net(make_shape(2, {3, 4}, 2), rng);
  randomise(net.parameters(), rng);
  const Parameters before = net.parameters();

  net.remove_hidden_neuron(1, 3);
  const Parameters& p = net.parameters();
  EXPECT_EQ(p.weights[0], before.weights[0]);
  EXPECT_EQ(p.weights[1], before.weights[1].topRows(3));
  EXPECT_EQ(p.biases[1], before.biases[1].head(3));
  EXPECT_EQ(p.weights[2], before.weights[2].leftCols(3));
  EXPECT_EQ(p.biases[2], before.biases[2]);
}

TEST(Network, RemovingASilentNeuronLeavesOutputsUnchanged) {
  Rng rng(14);
  Network net(make_shape(3, {4}, 2), rng);
  randomise(net.parameters(), rng);
  const Network before = net;
  net.add_hidden_neuron(0, rng);
  net.remove_hidden_neuron(0, 4);
  expect_same_parameters(net.parameters(), before.parameters());
}

TEST(Network, InsertAndRemoveOutputsLeaveTheOtherOutputsUnchanged) {
  Rng rng(15);
  Network net(make_shape(3, {5}, 3), rng);
  randomise(net.parameters(), rng);
  const Network before = net;

  Vector new_biases(2);
  new_biases << 0.25, -0.75;
  net.insert_outputs(1, new_biases);
  ASSERT_EQ(net.outputs(), 5u);

  Network::Workspace ws_before, ws_after;
  for (int n = 0; n < 50; ++n) {
    const Vector input = random_vector(rng, 3, -2, 2);
    const Vector old_out = before.forward(input, ws_before);
    const Vector new_out = net.forward(input, ws_after);
    EXPECT_NEAR(new_out[0], old_out[0], by_scalar(1e-13, 1e-6));
    EXPECT_EQ(new_out[1], 0.25);  // zero weights: the output is its bias
    EXPECT_EQ(new_out[2], -0.75);
    EXPECT_NEAR(new_out[3], old_out[1], by_scalar(1e-13, 1e-6));
    EXPECT_NEAR(new_out[4], old_out[2], by_scalar(1e-13, 1e-6));
  }

  net.remove_outputs(1, 2);
  expect_same_parameters(net.parameters(), before.parameters());
}

TEST(Network, OutputsCanBeInsertedAtEitherEnd) {
  Rng rng(16);
  Network net(make_shape(2, {3}, 2), rng);
  randomise(net.parameters(), rng);
  const Network before = net;
  net.insert_outputs(0, Vector::Constant(1, 1.5));
  net.insert_outputs(3, Vector::Constant(1, -1.5));
  ASSERT_EQ(net.outputs(), 4u);
  Network::Workspace ws_before, ws_after;
  const Vector input = random_vector(rng, 2);
  const Vector old_out = before.forward(input, ws_before);
  const Vector new_out = net.forward(input, ws_after);
  EXPECT_EQ(new_out[0], 1.5);
  EXPECT_NEAR(new_out[1], old_out[0], by_scalar(1e-13, 1e-6));
  EXPECT_NEAR(new_out[2], old_out[1], by_scalar(1e-13, 1e-6));
  EXPECT_EQ(new_out[3], -1.5);

  net.remove_outputs(3, 1);
  net.remove_outputs(0, 1);
  expect_same_parameters(net.parameters(), before.parameters());
}

// --- Bad arguments -------------------------------------------------------------------------------

TEST(Network, RejectsZeroInputs) {
  Rng rng(1);
  EXPECT_THROW(Network(make_shape(0, {3}, 1), rng), std::invalid_argument);
}

TEST(Network, RejectsZeroOutputs) {
  Rng rng(1);
  EXPECT_THROW(Network(make_shape(2, {3}, 0), rng), std::invalid_argument);
}

TEST(Network, RejectsAZeroWidthHiddenLayer) {
  Rng rng(1);
  EXPECT_THROW(Network(make_shape(2, {0}, 1), rng), std::invalid_argument);
  EXPECT_THROW(Network(make_shape(2, {3, 0}, 1), rng), std::invalid_argument);
  EXPECT_THROW(Network(make_shape(2, {3, 2, 0}, 1), rng), std::invalid_argument);
}

TEST(Network, RefusesToRemoveTheLastNeuronOfALayer) {
  Rng rng(2);
  Network net(make_shape(2, {1, 3}, 1), rng);
  const Parameters before = net.parameters();
  EXPECT_THROW(net.remove_hidden_neuron(0, 0), std::invalid_argument);
  expect_same_parameters(net.parameters(), before);
}

TEST(Network, RejectsEditsOfMissingLayersAndNeurons) {
  Rng rng(2);
  Network net(make_shape(2, {3}, 2), rng);
  const Parameters before = net.parameters();
  EXPECT_THROW(net.remove_hidden_neuron(0, 3), std::invalid_argument);
  EXPECT_THROW(net.remove_hidden_neuron(1, 0), std::invalid_argument);
  EXPECT_THROW(net.add_hidden_neuron(1, rng), std::invalid_argument);
  EXPECT_THROW(net.insert_outputs(3, Vector::Zero(1)), std::invalid_argument);
  EXPECT_THROW(net.remove_outputs(0, 2), std::invalid_argument);  // would leave no output
  EXPECT_THROW(net.remove_outputs(1, 2), std::invalid_argument);  // past the end
  expect_same_parameters(net.parameters(), before);

  Network flat(make_shape(2, {}, 1), rng);
  EXPECT_THROW(flat.add_hidden_neuron(0, rng), std::invalid_argument);
}

TEST(Network, AssignRejectsLayersThatDoNotChain) {
  Rng rng(3);
  Network net(make_shape(2, {3}, 1), rng);
  const Parameters before = net.parameters();

  Parameters broken;
  broken.weights = {Matrix::Zero(3, 2), Matrix::Zero(1, 4)};  // layer 1 expects 4 inputs, gets 3
  broken.biases = {Vector::Zero(3), Vector::Zero(1)};
  EXPECT_THROW(net.assign(broken, Activation::tanh, Activation::linear), std::invalid_argument);

  Parameters bias_mismatch;
  bias_mismatch.weights = {Matrix::Zero(3, 2), Matrix::Zero(1, 3)};
  bias_mismatch.biases = {Vector::Zero(2), Vector::Zero(1)};
  EXPECT_THROW(net.assign(bias_mismatch, Activation::tanh, Activation::linear),
               std::invalid_argument);

  Parameters missing_bias;
  missing_bias.weights = {Matrix::Zero(3, 2), Matrix::Zero(1, 3)};
  missing_bias.biases = {Vector::Zero(3)};
  EXPECT_THROW(net.assign(missing_bias, Activation::tanh, Activation::linear),
               std::invalid_argument);

  Parameters zero_inputs;
  zero_inputs.weights = {Matrix::Zero(3, 0), Matrix::Zero(1, 3)};
  zero_inputs.biases = {Vector::Zero(3), Vector::Zero(1)};
  EXPECT_THROW(net.assign(zero_inputs, Activation::tanh, Activation::linear),
               std::invalid_argument);

  EXPECT_THROW(net.assign(Parameters{}, Activation::tanh, Activation::linear),
               std::invalid_argument);
  expect_same_parameters(net.parameters(), before);
  EXPECT_EQ(net.hidden_activation(), Activation::tanh);
}

TEST(Network, AssignAcceptsLayersThatChain) {
  Rng rng(4);
  Network net(make_shape(2, {3}, 1), rng);
  Parameters p;
  p.weights = {Matrix::Constant(5, 4, 0.1), Matrix::Constant(2, 5, 0.2)};
  p.biases = {Vector::Constant(5, 0.3), Vector::Constant(2, 0.4)};
  net.assign(p, Activation::sigmoid, Activation::tanh);
  EXPECT_EQ(net.inputs(), 4u);
  EXPECT_EQ(net.outputs(), 2u);
  EXPECT_EQ(net.hidden_width(0), 5u);
  EXPECT_EQ(net.hidden_activation(), Activation::sigmoid);
  EXPECT_EQ(net.output_activation(), Activation::tanh);
  expect_same_parameters(net.parameters(), p);
}

}  // namespace
}  // namespace fido::nn
