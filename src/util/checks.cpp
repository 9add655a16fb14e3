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

void check_action_box(std::string_view owner, const std::vector<double>& action_min,
                      const std::vector<double>& action_max, std::size_t max_dims) {
  if (action_min.empty()) fail_field(owner, "action_min", "{}", "the action box must have at least one dimension");
  if (action_min.size() > max_dims) {
    fail_field(owner, "action_min", std::to_string(action_min.size()) + " entries",
               "must have at most " + std::to_string(max_dims));
  }
  if (action_min.size() != action_max.size()) {
    fail_field(owner, "action_max", std::to_string(action_max.size()) + " entries",
               "must have as many entries as action_min");
  }
  for (std::size_t d = 0; d < action_min.size(); ++d) {
    const std::string i = "[" + std::to_string(d) + "]";
    if (!std::isfinite(action_min[d])) fail_field(owner, "action_min" + i, std::to_string(action_min[d]), "must be finite");
    if (!std::isfinite(action_max[d])) fail_field(owner, "action_max" + i, std::to_string(action_max[d]), "must be finite");
    if (!(action_min[d] < action_max[d])) {
      fail_field(owner, "action_max" + i, std::to_string(action_max[d]), "must be greater than action_min");
    }
  }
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
