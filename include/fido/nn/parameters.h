// The weights and biases of a feed-forward network, and anything shaped like them.
//
// Gradients, trainer moments and pruning statistics all mirror a network's parameters, so they
// share this one type. The shape edits below (insert or erase a hidden neuron, insert or erase
// outputs) apply to any of them, which keeps a network and its trainer state aligned when the
// architecture search changes the model.
#pragma once

#include <cstddef>
#include <vector>

#include "fido/scalar.h"

namespace fido::nn {

struct Parameters {
  // weights[l] maps layer l's inputs to its outputs: rows = outputs, cols = inputs.
  std::vector<Matrix> weights;
  std::vector<Vector> biases;

  std::size_t layer_count() const { return weights.size(); }
  std::size_t count() const;  // total number of scalars

  void set_zero();
  // Resizes to the shape of `other` (values become zero).
  void zeros_like(const Parameters& other);
  bool same_shape(const Parameters& other) const;
  bool all_finite() const;

  // this += scale * other (shapes must match).
  void add_scaled(const Parameters& other, Scalar scale);
};

// Shape edits. `hidden_layer` counts hidden layers from 0 (the first layer after the inputs).
// A new neuron's incoming and outgoing weights are zero; callers randomise what they need.
void insert_hidden_neuron(Parameters& p, std::size_t hidden_layer, std::size_t index);
void erase_hidden_neuron(Parameters& p, std::size_t hidden_layer, std::size_t index);
// Inserts `count` zero outputs at `index` of the last layer, or erases them.
void insert_outputs(Parameters& p, std::size_t index, std::size_t count);
void erase_outputs(Parameters& p, std::size_t index, std::size_t count);

}  // namespace fido::nn
