// Neuron activation functions (paper §2.1: output = O(activation)).
#pragma once

#include <cstdint>
#include <string_view>

#include "fido/scalar.h"

namespace fido::nn {

enum class Activation : std::uint8_t { sigmoid = 0, tanh = 1, relu = 2, linear = 3 };

// Applies `activation` to every element of `values`, in place.
void activate(Activation activation, Vector& values);

// Multiplies `gradient` element-wise by the derivative of `activation`, expressed through the
// activation's *output* `outputs` (sigmoid: y(1-y), tanh: 1-y^2, relu: [y>0], linear: 1).
void scale_by_derivative(Activation activation, const Vector& outputs, Vector& gradient);

std::string_view to_string(Activation activation);

// True when `code` names one of the enumerators (used when reading a model).
bool is_valid_activation(std::uint8_t code);

}  // namespace fido::nn
