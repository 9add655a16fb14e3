// Test tolerances that follow the build's internal scalar (FIDO_SCALAR, include/fido/scalar.h).
//
// A double build keeps the tight figures its tests were written with. A float build (24-bit
// mantissa, epsilon 1.2e-7) cannot meet them: sums of a few dozen terms already differ from the
// double reference in the 7th digit, and a central difference with h = 1e-6 is pure rounding
// noise. Each test states both figures at the call, so a reader sees what each build promises.
#pragma once

#include <algorithm>
#include <cmath>
#include <limits>
#include <type_traits>

#include "fido/scalar.h"

namespace fido::testing {

inline constexpr bool kFloatScalar = std::is_same_v<Scalar, float>;
inline constexpr double kScalarEpsilon = std::numeric_limits<Scalar>::epsilon();

// `for_double` in a double build, `for_float` in a float build.
constexpr double by_scalar(double for_double, double for_float) {
  return kFloatScalar ? for_float : for_double;
}

// For a value computed by a few scalar operations and compared with a reference worked out in
// double: `for_double` in a double build; in a float build the larger of `for_double` and 16
// float epsilons relative to |expected| (with a floor of 1e-6 for references at zero).
inline double near_tolerance(double expected, double for_double) {
  if (!kFloatScalar) return for_double;
  return std::max(for_double, 16 * kScalarEpsilon * std::max(std::abs(expected), 1e-6));
}

// Step for central differences: near cbrt(epsilon), where truncation (h^2) and rounding
// (epsilon / h) errors balance: 1e-6 for double, 3e-3 for float. Gradient checks must also
// divide by the step the scalar really took (see actual_step), not by h.
inline constexpr double kFiniteDifferenceStep = by_scalar(1e-6, 3e-3);

// The distance between saved + h and saved - h once both are rounded to the scalar.
inline double actual_step(Scalar saved, double h) {
  return static_cast<double>(static_cast<Scalar>(saved + h)) -
         static_cast<double>(static_cast<Scalar>(saved - h));
}

}  // namespace fido::testing
