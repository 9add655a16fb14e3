#include "fido/nn/network.h"

#include <cmath>
#include <stdexcept>
#include <string>

#include "fido/assert.h"

namespace fido::nn {
namespace {

// Uniform Glorot/Xavier initialisation: U(-r, r) with r = sqrt(6 / (fan_in + fan_out)).
void glorot_fill(Matrix& weights, Rng& rng) {
  const double r = std::sqrt(6.0 / static_cast<double>(weights.rows() + weights.cols()));
  for (Eigen::Index j = 0; j < weights.cols(); ++j) {
    for (Eigen::Index i = 0; i < weights.rows(); ++i) {
      weights(i, j) = static_cast<Scalar>(rng.uniform(-r, r));
    }
  }
}

}  // namespace

Network::Network(const NetworkShape& shape, Rng& rng)
    : hidden_activation_(shape.hidden_activation), output_activation_(shape.output_activation) {
  if (shape.inputs == 0) throw std::invalid_argument("Network: inputs must be > 0");
  if (shape.outputs == 0) throw std::invalid_argument("Network: outputs must be > 0");
  std::size_t previous = shape.inputs;
  auto add_layer = [&](std::size_t width) {
    Matrix w(static_cast<Eigen::Index>(width), static_cast<Eigen::Index>(previous));
    glorot_fill(w, rng);
    params_.weights.push_back(std::move(w));
    params_.biases.push_back(Vector::Zero(static_cast<Eigen::Index>(width)));
    previous = width;
  };
  for (std::size_t l = 0; l < shape.hidden.size(); ++l) {
    if (shape.hidden[l] == 0) {
      throw std::invalid_argument("Network: hidden layer " + std::to_string(l) + " has 0 neurons");
    }
    add_layer(shape.hidden[l]);
  }
  add_layer(shape.outputs);
}

const Vector& Network::forward(const Eigen::Ref<const Vector>& input, Workspace& ws) const {
  if (input.size() != static_cast<Eigen::Index>(inputs())) {
    throw std::invalid_argument("Network: input has " + std::to_string(input.size()) +
                                " values, expected " + std::to_string(inputs()));
  }
  const std::size_t layers = params_.layer_count();
  ws.activations.resize(layers + 1);
  ws.activations[0] = input;
  for (std::size_t l = 0; l < layers; ++l) {
    Vector& out = ws.activations[l + 1];
    out.resize(params_.biases[l].size());
    out.noalias() = params_.weights[l] * ws.activations[l];
    out += params_.biases[l];
    activate(l + 1 == layers ? output_activation_ : hidden_activation_, out);
  }
  return ws.activations[layers];
}

void Network::backward(Workspace& ws, const Eigen::Ref<const Vector>& output_gradient,
                       Parameters& gradient) const {
  const std::size_t layers = params_.layer_count();
  FIDO_ASSERT(ws.activations.size() == layers + 1);
  FIDO_ASSERT(gradient.same_shape(params_));
  ws.deltas.resize(layers);
  ws.deltas[layers - 1] = output_gradient;
  for (std::size_t l = layers; l-- > 0;) {
    Vector& delta = ws.deltas[l];
    scale_by_derivative(l + 1 == layers ? output_activation_ : hidden_activation_,
                        ws.activations[l + 1], delta);
    gradient.weights[l].noalias() += delta * ws.activations[l].transpose();
    gradient.biases[l] += delta;
    if (l > 0) {
      ws.deltas[l - 1].resize(params_.weights[l].cols());
      ws.deltas[l - 1].noalias() = params_.weights[l].transpose() * delta;
    }
  }
}

std::size_t Network::add_hidden_neuron(std::size_t hidden_layer, Rng& rng) {
  if (hidden_layer >= hidden_layers()) throw std::invalid_argument("Network: no such hidden layer");
  const std::size_t index = hidden_width(hidden_layer);
  insert_hidden_neuron(params_, hidden_layer, index);
  Matrix& incoming = params_.weights[hidden_layer];
  const double r = std::sqrt(6.0 / static_cast<double>(incoming.rows() + incoming.cols()));
  for (Eigen::Index j = 0; j < incoming.cols(); ++j) {
    incoming(static_cast<Eigen::Index>(index), j) = static_cast<Scalar>(rng.uniform(-r, r));
  }
  return index;
}

void Network::remove_hidden_neuron(std::size_t hidden_layer, std::size_t index) {
  if (hidden_layer >= hidden_layers()) throw std::invalid_argument("Network: no such hidden layer");
  if (index >= hidden_width(hidden_layer)) throw std::invalid_argument("Network: no such neuron");
  if (hidden_width(hidden_layer) == 1) {
    throw std::invalid_argument("Network: cannot remove the last neuron of a hidden layer");
  }
  erase_hidden_neuron(params_, hidden_layer, index);
}

void Network::insert_outputs(std::size_t index, const Vector& biases) {
  if (index > outputs()) throw std::invalid_argument("Network: output index out of range");
  nn::insert_outputs(params_, index, static_cast<std::size_t>(biases.size()));
  params_.biases.back().segment(static_cast<Eigen::Index>(index), biases.size()) = biases;
}

void Network::remove_outputs(std::size_t index, std::size_t count) {
  if (index + count > outputs() || count >= outputs()) {
    throw std::invalid_argument("Network: cannot remove those outputs");
  }
  erase_outputs(params_, index, count);
}

std::size_t Network::inputs() const {
  return params_.weights.empty() ? 0 : static_cast<std::size_t>(params_.weights.front().cols());
}

std::size_t Network::outputs() const {
  return params_.biases.empty() ? 0 : static_cast<std::size_t>(params_.biases.back().size());
}

std::size_t Network::hidden_width(std::size_t hidden_layer) const {
  FIDO_ASSERT(hidden_layer < hidden_layers());
  return static_cast<std::size_t>(params_.biases[hidden_layer].size());
}

std::size_t Network::hidden_neurons() const {
  std::size_t total = 0;
  for (std::size_t l = 0; l < hidden_layers(); ++l) total += hidden_width(l);
  return total;
}

NetworkShape Network::shape() const {
  NetworkShape s;
  s.inputs = inputs();
  s.outputs = outputs();
  s.hidden.clear();
  for (std::size_t l = 0; l < hidden_layers(); ++l) s.hidden.push_back(hidden_width(l));
  s.hidden_activation = hidden_activation_;
  s.output_activation = output_activation_;
  return s;
}

void Network::assign(Parameters params, Activation hidden, Activation output) {
  if (params.weights.empty() || params.weights.size() != params.biases.size()) {
    throw std::invalid_argument("Network: parameters have no layers or mismatched biases");
  }
  for (std::size_t l = 0; l < params.weights.size(); ++l) {
    if (params.weights[l].rows() != params.biases[l].size() || params.weights[l].rows() == 0 ||
        params.weights[l].cols() == 0) {
      throw std::invalid_argument("Network: layer " + std::to_string(l) + " is malformed");
    }
    if (l > 0 && params.weights[l].cols() != params.weights[l - 1].rows()) {
      throw std::invalid_argument("Network: layer " + std::to_string(l) + " does not chain");
    }
  }
  params_ = std::move(params);
  hidden_activation_ = hidden;
  output_activation_ = output;
}

}  // namespace fido::nn
