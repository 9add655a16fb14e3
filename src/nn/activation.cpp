#include "fido/nn/activation.h"

#include "fido/assert.h"

namespace fido::nn {

void activate(Activation activation, Vector& values) {
  switch (activation) {
    case Activation::sigmoid:
      values = (Scalar(1) + (-values.array()).exp()).inverse().matrix();
      return;
    case Activation::tanh:
      values = values.array().tanh().matrix();
      return;
    case Activation::relu:
      values = values.cwiseMax(Scalar(0));
      return;
    case Activation::linear:
      return;
  }
  FIDO_ASSERT(false && "unknown activation");
}

void scale_by_derivative(Activation activation, const Vector& outputs, Vector& gradient) {
  switch (activation) {
    case Activation::sigmoid:
      gradient.array() *= outputs.array() * (Scalar(1) - outputs.array());
      return;
    case Activation::tanh:
      gradient.array() *= Scalar(1) - outputs.array().square();
      return;
    case Activation::relu:
      gradient.array() *= (outputs.array() > Scalar(0)).template cast<Scalar>();
      return;
    case Activation::linear:
      return;
  }
  FIDO_ASSERT(false && "unknown activation");
}

std::string_view to_string(Activation activation) {
  switch (activation) {
    case Activation::sigmoid: return "sigmoid";
    case Activation::tanh: return "tanh";
    case Activation::relu: return "relu";
    case Activation::linear: return "linear";
  }
  return "unknown";
}

bool is_valid_activation(std::uint8_t code) { return code <= static_cast<std::uint8_t>(Activation::linear); }

}  // namespace fido::nn
