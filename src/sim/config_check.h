// Config validation for the simulator's config structs: one message form, "Owner.field = value:
// must be rule". Internal to src/sim/.
#pragma once

#include <cmath>
#include <stdexcept>
#include <string>

namespace fido::sim::detail {

// Throws std::invalid_argument("owner.field = value: must be rule") unless `ok`.
inline void require_field(bool ok, const char* owner, const char* field, double value,
                          const char* rule) {
  if (ok) return;
  throw std::invalid_argument(std::string(owner) + "." + field + " = " + std::to_string(value) +
                              ": must be " + rule);
}

// A finite value > 0.
inline void require_positive(const char* owner, const char* field, double value) {
  require_field(std::isfinite(value) && value > 0.0, owner, field, value, "finite and > 0");
}

// A finite value >= 0 (a noise level).
inline void require_non_negative(const char* owner, const char* field, double value) {
  require_field(std::isfinite(value) && value >= 0.0, owner, field, value, "finite and >= 0");
}

// `config` after config.validate() (which throws for a bad one): for constructors' initializer
// lists, so that nothing is built from a bad config.
template <class Config>
const Config& validated(const Config& config) {
  config.validate();
  return config;
}

}  // namespace fido::sim::detail
