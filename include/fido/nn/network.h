// A feed-forward neural network (paper §2.2) trained by backpropagation (§2.3).
//
// Any number of hidden layers, each with its own width; one activation for the hidden layers and
// one for the output layer (linear by default). Forward and backward passes write into a
// caller-owned Workspace so that, once warmed up, they allocate nothing. A Network is a value:
// copy it to branch a model, move it cheaply. Not thread-safe; a const Network may be shared by
// threads that each use their own Workspace.
#pragma once

#include <cstddef>
#include <vector>

#include "fido/nn/activation.h"
#include "fido/nn/parameters.h"
#include "fido/rng.h"
#include "fido/scalar.h"

namespace fido::nn {

struct NetworkShape {
  std::size_t inputs = 1;
  std::vector<std::size_t> hidden = {12};  // neurons per hidden layer; may be empty
  std::size_t outputs = 1;
  Activation hidden_activation = Activation::tanh;
  Activation output_activation = Activation::linear;
};

class Network {
 public:
  // Reused buffers for one forward/backward pass.
  struct Workspace {
    std::vector<Vector> activations;  // [0] = input, [l+1] = output of layer l
    std::vector<Vector> deltas;       // dLoss/d(pre-activation) per layer
  };

  Network() = default;
  // Seeded initialisation: uniform Glorot weights, zero biases. Throws std::invalid_argument for
  // zero inputs, zero outputs or a zero-width hidden layer.
  Network(const NetworkShape& shape, Rng& rng);

  // Runs the network on `input`. The result lives in `ws` until its next use. Throws
  // std::invalid_argument when input.size() != inputs().
  const Vector& forward(const Eigen::Ref<const Vector>& input, Workspace& ws) const;

  // Given `ws` from forward() and dLoss/dOutput, *adds* dLoss/dParameters into `gradient`, which
  // must have this network's shape (see Parameters::zeros_like).
  void backward(Workspace& ws, const Eigen::Ref<const Vector>& output_gradient,
                Parameters& gradient) const;

  // Adds a neuron at the end of hidden layer `hidden_layer`. Its incoming weights are random and
  // its outgoing weights zero, so the network's outputs do not change. Returns its index.
  std::size_t add_hidden_neuron(std::size_t hidden_layer, Rng& rng);
  // Removes one neuron; the rest keep their weights.
  void remove_hidden_neuron(std::size_t hidden_layer, std::size_t index);
  // Inserts `count` outputs at `index` with zero weights and the given biases (the new outputs'
  // initial values), or removes them. The other outputs do not change.
  void insert_outputs(std::size_t index, const Vector& biases);
  void remove_outputs(std::size_t index, std::size_t count);

  std::size_t inputs() const;
  std::size_t outputs() const;
  std::size_t hidden_layers() const { return params_.layer_count() - 1; }
  std::size_t hidden_width(std::size_t hidden_layer) const;
  std::size_t hidden_neurons() const;  // over all hidden layers

  Activation hidden_activation() const { return hidden_activation_; }
  Activation output_activation() const { return output_activation_; }
  NetworkShape shape() const;

  Parameters& parameters() { return params_; }
  const Parameters& parameters() const { return params_; }

  // Replaces everything; used by model loading. Throws std::invalid_argument when the layers do not
  // chain (each layer's inputs = the previous layer's outputs).
  void assign(Parameters params, Activation hidden, Activation output);

 private:
  Parameters params_;
  Activation hidden_activation_ = Activation::tanh;
  Activation output_activation_ = Activation::linear;
};

}  // namespace fido::nn
