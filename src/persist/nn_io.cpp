#include "persist/nn_io.h"

#include <stdexcept>
#include <string>

namespace fido::persist {

void write_parameters(ByteWriter& w, const nn::Parameters& p) {
  w.size(p.layer_count());
  for (std::size_t l = 0; l < p.layer_count(); ++l) {
    w.matrix(p.weights[l]);
    w.vector(p.biases[l]);
  }
}

nn::Parameters read_parameters(ByteReader& r, const char* what) {
  nn::Parameters p;
  const std::size_t layers = r.count(16, what);
  for (std::size_t l = 0; l < layers; ++l) {
    p.weights.push_back(r.matrix(what));
    p.biases.push_back(r.vector(what));
  }
  return p;
}

nn::Activation read_activation(ByteReader& r) {
  const std::uint8_t code = r.u8();
  if (!nn::is_valid_activation(code)) r.fail("unknown activation code " + std::to_string(code));
  return static_cast<nn::Activation>(code);
}

void write_network(ByteWriter& w, const nn::Network& net) {
  w.u8(static_cast<std::uint8_t>(net.hidden_activation()));
  w.u8(static_cast<std::uint8_t>(net.output_activation()));
  write_parameters(w, net.parameters());
}

nn::Network read_network(ByteReader& r) {
  const nn::Activation hidden = read_activation(r);
  const nn::Activation output = read_activation(r);
  nn::Parameters params = read_parameters(r, "network parameters");
  nn::Network net;
  try {
    net.assign(std::move(params), hidden, output);
  } catch (const std::invalid_argument& e) {
    r.fail(e.what());
  }
  return net;
}

void write_trainer_config(ByteWriter& w, const nn::TrainerConfig& c) {
  w.u8(static_cast<std::uint8_t>(c.kind));
  w.f64(c.learning_rate);
  w.f64(c.momentum);
  w.f64(c.rho);
  w.f64(c.epsilon);
  w.f64(c.beta1);
  w.f64(c.beta2);
}

nn::TrainerConfig read_trainer_config(ByteReader& r) {
  nn::TrainerConfig c;
  c.kind = static_cast<nn::TrainerKind>(r.u8());
  c.learning_rate = r.f64();
  c.momentum = r.f64();
  c.rho = r.f64();
  c.epsilon = r.f64();
  c.beta1 = r.f64();
  c.beta2 = r.f64();
  try {
    c.validate();
  } catch (const std::invalid_argument& e) {
    r.fail(e.what());
  }
  return c;
}

void write_trainer_state(ByteWriter& w, const nn::Trainer& t) {
  w.u64(t.steps());
  write_parameters(w, t.first_state());
  write_parameters(w, t.second_state());
}

void read_trainer_state(ByteReader& r, nn::Trainer& t, const nn::Network& net) {
  t.reset();
  t.set_steps(r.u64());
  nn::Parameters first = read_parameters(r, "trainer state");
  nn::Parameters second = read_parameters(r, "trainer state");
  const bool empty = first.layer_count() == 0 && second.layer_count() == 0;
  if (!empty && (!first.same_shape(net.parameters()) || !second.same_shape(net.parameters()))) {
    r.fail("trainer state does not match the network's shape");
  }
  t.first_state() = std::move(first);
  t.second_state() = std::move(second);
}

}  // namespace fido::persist
