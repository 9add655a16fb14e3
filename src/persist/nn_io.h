// How the network and trainer types are persisted inside a model payload (archive.h).
#pragma once

#include <stdexcept>

#include "fido/nn/network.h"
#include "fido/nn/trainer.h"
#include "persist/archive.h"

namespace fido::persist {

// A layer count, then each layer's weight matrix and bias vector.
template <class Ar, Persisted<nn::Parameters> P>
void serialize(Ar& ar, P& p) {
  std::size_t layers = p.layer_count();
  ar.count(layers, 16, "layer count");  // a matrix's two sizes at least
  if constexpr (Ar::loading) {
    p.weights.resize(layers);
    p.biases.resize(layers);
  }
  for (std::size_t l = 0; l < layers; ++l) {
    ar(p.weights[l], "weights");
    ar(p.biases[l], "biases");
  }
}

// Throws ModelError unless `a` is one of the enumerators.
void check_activation(Reader& ar, nn::Activation a);

// The activations, then the parameters; a reader rebuilds the network from them, which checks
// that the layers fit together.
template <class Ar, Persisted<nn::Network> N>
void serialize(Ar& ar, N& net) {
  nn::Activation hidden{}, output{};
  nn::Parameters params;
  ar.staged(net.hidden_activation(), hidden, "hidden activation");
  ar.staged(net.output_activation(), output, "output activation");
  ar.staged(net.parameters(), params, "network parameters");
  if constexpr (Ar::loading) {
    check_activation(ar, hidden);
    check_activation(ar, output);
    try {
      net.assign(std::move(params), hidden, output);
    } catch (const std::invalid_argument& e) {
      ar.fail(e.what());
    }
  }
}

template <class Ar, Persisted<nn::TrainerConfig> C>
void serialize(Ar& ar, C& c) {
  ar(c.kind, "trainer kind");
  ar(c.learning_rate, "trainer learning_rate");
  ar(c.momentum, "trainer momentum");
  ar(c.rho, "trainer rho");
  ar(c.epsilon, "trainer epsilon");
  ar(c.beta1, "trainer beta1");
  ar(c.beta2, "trainer beta2");
  if constexpr (Ar::loading) {
    try {
      c.validate();
    } catch (const std::invalid_argument& e) {
      ar.fail(e.what());
    }
  }
}

// The trainer's state (its config is persisted with the owning learner's config): the step count
// and the two parameter-shaped states. A reader rejects states whose shape does not match `net`
// (empty states are allowed: a trainer that has not stepped yet).
template <class Ar, Persisted<nn::Trainer> T>
void serialize_trainer_state(Ar& ar, T& t, const nn::Network& net) {
  std::uint64_t steps = t.steps();
  nn::Parameters first, second;
  ar(steps, "trainer steps");
  ar.staged(t.first_state(), first, "trainer state");
  ar.staged(t.second_state(), second, "trainer state");
  if constexpr (Ar::loading) {
    const bool empty = first.layer_count() == 0 && second.layer_count() == 0;
    ar.require(empty || (first.same_shape(net.parameters()) && second.same_shape(net.parameters())),
               "trainer state does not match the network's shape");
    t.reset();
    t.set_steps(steps);
    t.first_state() = std::move(first);
    t.second_state() = std::move(second);
  }
}

}  // namespace fido::persist
