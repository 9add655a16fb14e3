#include "fido/nn/parameters.h"

#include "fido/assert.h"

namespace fido::nn {
namespace {

void erase_rows(Matrix& m, Eigen::Index row, Eigen::Index count) {
  const Eigen::Index below = m.rows() - row - count;
  if (below > 0) m.middleRows(row, below) = m.bottomRows(below).eval();
  m.conservativeResize(m.rows() - count, Eigen::NoChange);
}

void erase_col(Matrix& m, Eigen::Index col) {
  const Eigen::Index right = m.cols() - col - 1;
  if (right > 0) m.middleCols(col, right) = m.rightCols(right).eval();
  m.conservativeResize(Eigen::NoChange, m.cols() - 1);
}

void erase_entries(Vector& v, Eigen::Index index, Eigen::Index count) {
  const Eigen::Index below = v.size() - index - count;
  if (below > 0) v.segment(index, below) = v.tail(below).eval();
  v.conservativeResize(v.size() - count);
}

void insert_rows(Matrix& m, Eigen::Index row, Eigen::Index count) {
  Matrix grown = Matrix::Zero(m.rows() + count, m.cols());
  grown.topRows(row) = m.topRows(row);
  grown.bottomRows(m.rows() - row) = m.bottomRows(m.rows() - row);
  m = std::move(grown);
}

void insert_entries(Vector& v, Eigen::Index index, Eigen::Index count) {
  Vector grown = Vector::Zero(v.size() + count);
  grown.head(index) = v.head(index);
  grown.tail(v.size() - index) = v.tail(v.size() - index);
  v = std::move(grown);
}

}  // namespace

std::size_t Parameters::count() const {
  std::size_t total = 0;
  for (std::size_t l = 0; l < weights.size(); ++l) {
    total += static_cast<std::size_t>(weights[l].size() + biases[l].size());
  }
  return total;
}

void Parameters::set_zero() {
  for (auto& w : weights) w.setZero();
  for (auto& b : biases) b.setZero();
}

void Parameters::zeros_like(const Parameters& other) {
  weights.resize(other.weights.size());
  biases.resize(other.biases.size());
  for (std::size_t l = 0; l < weights.size(); ++l) {
    weights[l].setZero(other.weights[l].rows(), other.weights[l].cols());
    biases[l].setZero(other.biases[l].size());
  }
}

bool Parameters::same_shape(const Parameters& other) const {
  if (weights.size() != other.weights.size() || biases.size() != other.biases.size()) return false;
  for (std::size_t l = 0; l < weights.size(); ++l) {
    if (weights[l].rows() != other.weights[l].rows() ||
        weights[l].cols() != other.weights[l].cols() ||
        biases[l].size() != other.biases[l].size()) {
      return false;
    }
  }
  return true;
}

bool Parameters::all_finite() const {
  for (std::size_t l = 0; l < weights.size(); ++l) {
    if (!weights[l].allFinite() || !biases[l].allFinite()) return false;
  }
  return true;
}

void Parameters::add_scaled(const Parameters& other, Scalar scale) {
  FIDO_ASSERT(same_shape(other));
  for (std::size_t l = 0; l < weights.size(); ++l) {
    weights[l] += scale * other.weights[l];
    biases[l] += scale * other.biases[l];
  }
}

void insert_hidden_neuron(Parameters& p, std::size_t hidden_layer, std::size_t index) {
  FIDO_ASSERT(hidden_layer + 1 < p.layer_count());
  const auto i = static_cast<Eigen::Index>(index);
  FIDO_ASSERT(i <= p.biases[hidden_layer].size());
  insert_rows(p.weights[hidden_layer], i, 1);
  insert_entries(p.biases[hidden_layer], i, 1);
  Matrix& next = p.weights[hidden_layer + 1];
  Matrix grown = Matrix::Zero(next.rows(), next.cols() + 1);
  grown.leftCols(i) = next.leftCols(i);
  grown.rightCols(next.cols() - i) = next.rightCols(next.cols() - i);
  next = std::move(grown);
}

void erase_hidden_neuron(Parameters& p, std::size_t hidden_layer, std::size_t index) {
  FIDO_ASSERT(hidden_layer + 1 < p.layer_count());
  const auto i = static_cast<Eigen::Index>(index);
  FIDO_ASSERT(i < p.biases[hidden_layer].size());
  erase_rows(p.weights[hidden_layer], i, 1);
  erase_entries(p.biases[hidden_layer], i, 1);
  erase_col(p.weights[hidden_layer + 1], i);
}

void insert_outputs(Parameters& p, std::size_t index, std::size_t count) {
  FIDO_ASSERT(p.layer_count() > 0);
  insert_rows(p.weights.back(), static_cast<Eigen::Index>(index), static_cast<Eigen::Index>(count));
  insert_entries(p.biases.back(), static_cast<Eigen::Index>(index), static_cast<Eigen::Index>(count));
}

void erase_outputs(Parameters& p, std::size_t index, std::size_t count) {
  FIDO_ASSERT(p.layer_count() > 0);
  FIDO_ASSERT(static_cast<Eigen::Index>(index + count) <= p.biases.back().size());
  erase_rows(p.weights.back(), static_cast<Eigen::Index>(index), static_cast<Eigen::Index>(count));
  erase_entries(p.biases.back(), static_cast<Eigen::Index>(index), static_cast<Eigen::Index>(count));
}

}  // namespace fido::nn
