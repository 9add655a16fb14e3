// Parameters: sizes, arithmetic, and the shape edits that keep a network and everything shaped like
// it (gradients, trainer moments) aligned.
#include "fido/nn/parameters.h"

#include <gtest/gtest.h>

#include <cstddef>
#include <cstdint>
#include <tuple>

#include "fido/rng.h"

namespace fido::nn {
namespace {

// A 3 -> 4 -> 2 -> 5 layout filled with distinct random values.
Parameters make_parameters(std::uint64_t seed) {
  Rng rng(seed);
  Parameters p;
  const Eigen::Index sizes[] = {3, 4, 2, 5};
  for (int l = 0; l < 3; ++l) {
    Matrix w(sizes[l + 1], sizes[l]);
    for (Eigen::Index i = 0; i < w.size(); ++i) w.data()[i] = rng.uniform(-1, 1);
    Vector b(sizes[l + 1]);
    for (Eigen::Index i = 0; i < b.size(); ++i) b[i] = rng.uniform(-1, 1);
    p.weights.push_back(w);
    p.biases.push_back(b);
  }
  return p;
}

void expect_equal(const Parameters& a, const Parameters& b) {
  ASSERT_TRUE(a.same_shape(b));
  for (std::size_t l = 0; l < a.layer_count(); ++l) {
    EXPECT_EQ(a.weights[l], b.weights[l]) << "layer " << l;
    EXPECT_EQ(a.biases[l], b.biases[l]) << "layer " << l;
  }
}

TEST(Parameters, CountIsEveryWeightAndBias) {
  const Parameters p = make_parameters(1);
  EXPECT_EQ(p.layer_count(), 3u);
  // (4*3 + 4) + (2*4 + 2) + (5*2 + 5)
  EXPECT_EQ(p.count(), 16u + 10u + 15u);
  EXPECT_EQ(Parameters{}.count(), 0u);
}

TEST(Parameters, ZerosLikeCopiesTheShapeAndZeroesTheValues) {
  const Parameters p = make_parameters(2);
  Parameters z = make_parameters(3);
  z.weights.pop_back();  // a different shape to start from
  z.biases.pop_back();
  z.zeros_like(p);
  ASSERT_TRUE(z.same_shape(p));
  EXPECT_EQ(z.count(), p.count());
  for (std::size_t l = 0; l < z.layer_count(); ++l) {
    EXPECT_TRUE(z.weights[l].isZero(0.0));
    EXPECT_TRUE(z.biases[l].isZero(0.0));
  }
}

TEST(Parameters, SetZeroKeepsTheShape) {
  Parameters p = make_parameters(4);
  const Parameters before = p;
  p.set_zero();
  EXPECT_TRUE(p.same_shape(before));
  for (std::size_t l = 0; l < p.layer_count(); ++l) {
    EXPECT_TRUE(p.weights[l].isZero(0.0));
    EXPECT_TRUE(p.biases[l].isZero(0.0));
  }
}

TEST(Parameters, SameShapeNoticesEveryDifference) {
  const Parameters p = make_parameters(5);
  EXPECT_TRUE(p.same_shape(p));
  EXPECT_TRUE(p.same_shape(make_parameters(6)));

  Parameters fewer_layers = p;
  fewer_layers.weights.pop_back();
  fewer_layers.biases.pop_back();
  EXPECT_FALSE(p.same_shape(fewer_layers));
  EXPECT_FALSE(fewer_layers.same_shape(p));

  Parameters more_rows = p;
  more_rows.weights[1].conservativeResize(3, Eigen::NoChange);
  EXPECT_FALSE(p.same_shape(more_rows));

  Parameters more_cols = p;
  more_cols.weights[2].conservativeResize(Eigen::NoChange, 3);
  EXPECT_FALSE(p.same_shape(more_cols));

  Parameters longer_bias = p;
  longer_bias.biases[0].conservativeResize(5);
  EXPECT_FALSE(p.same_shape(longer_bias));

  Parameters missing_bias = p;
  missing_bias.biases.pop_back();
  EXPECT_FALSE(p.same_shape(missing_bias));
}

TEST(Parameters, AddScaledAddsElementwise) {
  Parameters a = make_parameters(7);
  const Parameters original = a;
  const Parameters b = make_parameters(8);
  const Scalar scale = -2.5;
  a.add_scaled(b, scale);
  // The reference is computed in the build's scalar, so float builds match exactly too.
  for (std::size_t l = 0; l < a.layer_count(); ++l) {
    for (Eigen::Index i = 0; i < a.weights[l].size(); ++i) {
      const Scalar expected = original.weights[l].data()[i] + scale * b.weights[l].data()[i];
      EXPECT_DOUBLE_EQ(a.weights[l].data()[i], expected);
    }
    for (Eigen::Index i = 0; i < a.biases[l].size(); ++i) {
      const Scalar expected = original.biases[l][i] + scale * b.biases[l][i];
      EXPECT_DOUBLE_EQ(a.biases[l][i], expected);
    }
  }
}

class HiddenNeuronEdit : public ::testing::TestWithParam<std::tuple<std::size_t, std::size_t>> {};

TEST_P(HiddenNeuronEdit, InsertAddsZeroRowAndColumnAndEraseUndoesIt) {
  const auto [layer, index] = GetParam();
  const Parameters original = make_parameters(9);
  Parameters p = original;
  const auto i = static_cast<Eigen::Index>(index);
  const Eigen::Index width = original.biases[layer].size();
  ASSERT_LE(i, width);

  insert_hidden_neuron(p, layer, index);
  // The neuron's incoming weights, bias and outgoing weights are new scalars.
  EXPECT_EQ(p.count(), original.count() + original.weights[layer].cols() + 1 +
                           original.weights[layer + 1].rows());
  ASSERT_EQ(p.biases[layer].size(), width + 1);
  EXPECT_TRUE(p.weights[layer].row(i).isZero(0.0));
  EXPECT_EQ(p.biases[layer][i], 0.0);
  EXPECT_TRUE(p.weights[layer + 1].col(i).isZero(0.0));
  // The others shift past it, unchanged.
  EXPECT_EQ(p.weights[layer].topRows(i), original.weights[layer].topRows(i));
  EXPECT_EQ(p.weights[layer].bottomRows(width - i), original.weights[layer].bottomRows(width - i));
  EXPECT_EQ(p.biases[layer].head(i), original.biases[layer].head(i));
  EXPECT_EQ(p.biases[layer].tail(width - i), original.biases[layer].tail(width - i));
  EXPECT_EQ(p.weights[layer + 1].leftCols(i), original.weights[layer + 1].leftCols(i));
  EXPECT_EQ(p.weights[layer + 1].rightCols(width - i),
            original.weights[layer + 1].rightCols(width - i));
  EXPECT_EQ(p.biases[layer + 1], original.biases[layer + 1]);
  for (std::size_t l = 0; l < p.layer_count(); ++l) {
    if (l == layer || l == layer + 1) continue;
    EXPECT_EQ(p.weights[l], original.weights[l]);
    EXPECT_EQ(p.biases[l], original.biases[l]);
  }

  erase_hidden_neuron(p, layer, index);
  expect_equal(p, original);
}

// Layer 0 has 4 neurons, layer 1 has 2: the first, a middle and the one-past-last positions.
INSTANTIATE_TEST_SUITE_P(Positions, HiddenNeuronEdit,
                         ::testing::Values(std::make_tuple(0u, 0u), std::make_tuple(0u, 2u),
                                           std::make_tuple(0u, 4u), std::make_tuple(1u, 0u),
                                           std::make_tuple(1u, 1u), std::make_tuple(1u, 2u)));

TEST(Parameters, EraseHiddenNeuronRemovesExactlyThatNeuron) {
  const Parameters original = make_parameters(10);
  Parameters p = original;
  erase_hidden_neuron(p, 0, 2);
  ASSERT_EQ(p.biases[0].size(), 3);
  const Eigen::Index kept[] = {0, 1, 3};
  for (Eigen::Index n = 0; n < 3; ++n) {
    EXPECT_EQ(p.weights[0].row(n), original.weights[0].row(kept[n]));
    EXPECT_EQ(p.biases[0][n], original.biases[0][kept[n]]);
    EXPECT_EQ(p.weights[1].col(n), original.weights[1].col(kept[n]));
  }
  EXPECT_EQ(p.weights[2], original.weights[2]);
}

TEST(Parameters, InsertOutputsAddsZeroRowsAndEraseUndoesIt) {
  const Parameters original = make_parameters(11);
  const Eigen::Index outputs = original.biases.back().size();
  for (std::size_t index = 0; index <= static_cast<std::size_t>(outputs); ++index) {
    Parameters p = original;
    insert_outputs(p, index, 3);
    const auto i = static_cast<Eigen::Index>(index);
    const Matrix& w = p.weights.back();
    const Matrix& ow = original.weights.back();
    ASSERT_EQ(w.rows(), outputs + 3);
    EXPECT_EQ(p.count(), original.count() + 3 * (ow.cols() + 1));
    EXPECT_TRUE(w.middleRows(i, 3).isZero(0.0));
    EXPECT_TRUE(p.biases.back().segment(i, 3).isZero(0.0));
    EXPECT_EQ(w.topRows(i), ow.topRows(i));
    EXPECT_EQ(w.bottomRows(outputs - i), ow.bottomRows(outputs - i));
    EXPECT_EQ(p.biases.back().head(i), original.biases.back().head(i));
    EXPECT_EQ(p.biases.back().tail(outputs - i), original.biases.back().tail(outputs - i));
    EXPECT_EQ(p.weights[0], original.weights[0]);

    erase_outputs(p, index, 3);
    expect_equal(p, original);
  }
}

TEST(Parameters, EraseOutputsRemovesExactlyThoseOutputs) {
  const Parameters original = make_parameters(12);
  Parameters p = original;
  erase_outputs(p, 1, 2);  // of 5: keeps 0, 3, 4
  ASSERT_EQ(p.biases.back().size(), 3);
  const Eigen::Index kept[] = {0, 3, 4};
  for (Eigen::Index n = 0; n < 3; ++n) {
    EXPECT_EQ(p.weights.back().row(n), original.weights.back().row(kept[n]));
    EXPECT_EQ(p.biases.back()[n], original.biases.back()[kept[n]]);
  }
}

TEST(Parameters, SameEditKeepsTwoParameterSetsAligned) {
  Parameters a = make_parameters(13);
  Parameters b;
  b.zeros_like(a);
  insert_hidden_neuron(a, 1, 1);
  insert_hidden_neuron(b, 1, 1);
  insert_outputs(a, 5, 2);
  insert_outputs(b, 5, 2);
  erase_hidden_neuron(a, 0, 0);
  erase_hidden_neuron(b, 0, 0);
  EXPECT_TRUE(a.same_shape(b));
  b.add_scaled(a, 1.0);
  expect_equal(a, b);
}

}  // namespace
}  // namespace fido::nn
