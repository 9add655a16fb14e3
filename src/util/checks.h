// Argument checks shared by the learners and configs: each throws std::invalid_argument with a
// message that names the owner, the field and the bad value, and changes nothing.
#pragma once

#include <cstddef>
#include <limits>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "fido/scalar.h"

namespace fido::util {

// "<owner>.<field> = <value>: <rule>"
[[noreturn]] void fail_field(std::string_view owner, std::string_view field, std::string_view value,
                             std::string_view rule);
inline void require_field(bool ok, std::string_view owner, std::string_view field, double value,
                          std::string_view rule) {
  if (!ok) fail_field(owner, field, std::to_string(value), rule);
}

// The largest input magnitude the internal scalar holds: DBL_MAX, or FLT_MAX in a float build.
inline constexpr double kMaxScalarInput = static_cast<double>(std::numeric_limits<Scalar>::max());

// Checks that `values` has `dims` finite entries, each within +-kMaxScalarInput, then copies them
// into `into` (already sized). `owner` and `what` name the caller and the argument in the message.
void copy_finite_state(std::string_view owner, std::string_view what, std::span<const double> values,
                       std::size_t dims, Vector& into);

// The action box of a continuous learner's config: min and max have the same number of entries,
// 1 to max_dims, each finite, with min < max per dimension. The message names action_min or
// action_max, the entry and its value, as every config field's does.
void check_action_box(std::string_view owner, const std::vector<double>& action_min,
                      const std::vector<double>& action_max, std::size_t max_dims);

// Throws unless `reward` is finite and |reward| <= kMaxRewardMagnitude.
void check_reward(std::string_view owner, double reward);

}  // namespace fido::util
