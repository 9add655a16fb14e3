#include "util/checks.h"

#include <cmath>
#include <limits>
#include <stdexcept>

#include "fido/learner.h"

namespace fido::util {

void fail_field(std::string_view owner, std::string_view field, std::string_view value,
                std::string_view rule) {
  throw std::invalid_argument(std::string(owner) + "." + std::string(field) + " = " +
                              std::string(value) + ": " + std::string(rule));
}

void copy_finite_state(std::string_view owner, std::string_view what, std::span<const double> values,
                       std::size_t dims, Vector& into) {
  if (values.size() != dims) {
    throw std::invalid_argument(std::string(owner) + ": " + std::string(what) + " has " +
                                std::to_string(values.size()) + " values, expected " +
                                std::to_string(dims));
  }
  for (std::size_t i = 0; i < values.size(); ++i) {
    if (!std::isfinite(values[i])) {
      throw std::invalid_argument(std::string(owner) + ": " + std::string(what) + "[" +
                                  std::to_string(i) + "] is not finite");
    }
    // In a float build (FIDO_SCALAR=float) a finite double beyond FLT_MAX would become inf in the
    // cast below and poison the network, so it is refused like a non-finite value.
    if (std::abs(values[i]) > kMaxScalarInput) {
      throw std::invalid_argument(std::string(owner) + ": " + std::string(what) + "[" +
                                  std::to_string(i) + "] = " + std::to_string(values[i]) +
                                  " is beyond the range of this build's scalar (|v| <= " +
                                  std::to_string(kMaxScalarInput) + ")");
    }
  }
  for (std::size_t i = 0; i < values.size(); ++i) {
    into[static_cast<Eigen::Index>(i)] = static_cast<Scalar>(values[i]);
  }
}

void check_reward(std::string_view owner, double reward) {
  if (!std::isfinite(reward)) {
    throw std::invalid_argument(std::string(owner) + ": reward is not finite");
  }
  if (std::abs(reward) > kMaxRewardMagnitude) {
    throw std::invalid_argument(std::string(owner) + ": reward " + std::to_string(reward) +
                                " is beyond +-1e6; scale rewards to about [-1, 1]");
  }
}

}  // namespace fido::util
