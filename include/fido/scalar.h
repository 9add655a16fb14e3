// The scalar type of the library's internal arithmetic.
//
// Double by default. Builds for single-precision FPUs define FIDO_SCALAR_FLOAT (CMake option
// FIDO_SCALAR=float). The public learner API stays in double either way; models are stored as
// doubles so that files move between builds.
#pragma once

#include <Eigen/Core>

namespace fido {

#if defined(FIDO_SCALAR_FLOAT)
using Scalar = float;
#else
using Scalar = double;
#endif

using Vector = Eigen::Matrix<Scalar, Eigen::Dynamic, 1>;
using Matrix = Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic>;

}  // namespace fido
