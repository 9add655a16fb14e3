// ControlSystemConfig::validate: every rule, with the field and the bad value in the message.
#include <cmath>
#include <stdexcept>
#include <string>

#include "fido/control_system.h"
#include "util/checks.h"

namespace fido {
namespace {

constexpr std::string_view kOwner = "ControlSystemConfig";

[[noreturn]] void bad(const std::string& field, const std::string& value, const char* rule) {
  util::fail_field(kOwner, field, value, rule);
}

void require(bool ok, const char* field, double value, const char* rule) {
  util::require_field(ok, kOwner, field, value, rule);
}

// Upper bounds on every count that sets work or memory per call. They sit far above any useful
// value; their job is to turn a corrupted or mistyped config (a model file whose checksum was
// repaired, say) into an error instead of a call that never returns.
void check_work_bounds(const ControlSystemConfig& c) {
  const auto cap = [](std::size_t value, std::size_t limit, const char* field) {
    if (value > limit) {
      util::fail_field(kOwner, field, std::to_string(value),
                       ("must be <= " + std::to_string(limit)).c_str());
    }
  };
  cap(c.state_dims, kMaxDimensions, "state_dims");
  cap(c.action_min.size(), kMaxDimensions, "action_min");
  cap(c.hidden_layers.size(), 16, "hidden_layers");
  cap(c.max_hidden, 4096, "max_hidden");
  cap(c.max_wires, 1024, "max_wires");
  cap(c.wire_steps, 1000, "wire_steps");
  cap(c.network_steps, 1000, "network_steps");
  cap(c.random_candidates, 4096, "random_candidates");
  cap(c.local_candidates, 4096, "local_candidates");
  cap(c.replay_capacity, std::size_t{1} << 20, "replay_capacity");
  cap(c.replay_max, 4096, "replay_max");
  cap(c.spsa_sample, 4096, "spsa_sample");
  cap(c.spsa_epochs, 100, "spsa_epochs");
  // Each count is bounded above; so is their product, the work of one call. One reward() does up
  // to (1 + replay_max) updates of wire_steps Eq. 4 gradients over max_wires wires plus
  // network_steps passes; one choose_action() values (wires + candidates) actions over the wires.
  const double update_work = static_cast<double>(1 + c.replay_max) *
                             static_cast<double>(c.wire_steps * c.max_wires + c.network_steps);
  if (update_work > 2e6) {
    util::fail_field(kOwner, "replay_max", std::to_string(c.replay_max),
                     "with wire_steps, max_wires and network_steps, one reward() would do more than "
                     "2e6 wire or network steps");
  }
  const double choice_work = static_cast<double>(c.max_wires + c.random_candidates + c.local_candidates) *
                             static_cast<double>(c.max_wires);
  if (choice_work > 4e6) {
    util::fail_field(kOwner, "random_candidates", std::to_string(c.random_candidates),
                     "with local_candidates and max_wires, one choose_action() would value more than "
                     "4e6 wire pairs");
  }
}

}  // namespace

void ControlSystemConfig::validate() const {
  require(state_dims > 0, "state_dims", static_cast<double>(state_dims), "must be > 0");
  util::check_action_box(kOwner, action_min, action_max, kMaxDimensions);
  for (std::size_t l = 0; l < hidden_layers.size(); ++l) {
    if (hidden_layers[l] < min_hidden || hidden_layers[l] > max_hidden) {
      bad("hidden_layers[" + std::to_string(l) + "]", std::to_string(hidden_layers[l]),
          "must lie in [min_hidden, max_hidden]");
    }
  }
  require(min_hidden >= 1 && min_hidden <= max_hidden, "min_hidden", static_cast<double>(min_hidden),
          "must be >= 1 and <= max_hidden");
  require(min_wires >= 1 && min_wires <= max_wires, "min_wires", static_cast<double>(min_wires),
          "must be >= 1 and <= max_wires");
  const auto w = static_cast<double>(initial_wires());
  require(w >= static_cast<double>(min_wires) && w <= static_cast<double>(max_wires), "wires", w,
          "must lie in [min_wires, max_wires]");
  if (!nn::is_valid_activation(static_cast<std::uint8_t>(hidden_activation))) {
    bad("hidden_activation", std::to_string(static_cast<int>(hidden_activation)), "unknown activation");
  }
  trainer.validate();
  require(std::isfinite(smoothing) && smoothing >= 0, "smoothing", smoothing, "must be >= 0");
  require(std::isfinite(interpolation_k) && interpolation_k > 0, "interpolation_k", interpolation_k,
          "must be > 0");
  require(learning_rate > 0 && learning_rate <= 1, "learning_rate", learning_rate, "must be in (0, 1]");
  require(discount >= 0 && discount < 1, "discount", discount, "must be in [0, 1)");
  require(std::isfinite(wire_action_step_size) && wire_action_step_size > 0, "wire_action_step_size",
          wire_action_step_size, "must be > 0");
  require(std::isfinite(wire_step_size) && wire_step_size > 0, "wire_step_size", wire_step_size,
          "must be > 0");
  require(network_steps >= 1, "network_steps", static_cast<double>(network_steps), "must be >= 1");
  require(std::isfinite(temperature_scale) && temperature_scale > 0, "temperature_scale",
          temperature_scale, "must be > 0");
  require(std::isfinite(temperature_floor) && temperature_floor > 0, "temperature_floor",
          temperature_floor, "must be > 0");
  require(std::isfinite(temperature_ceiling) && temperature_ceiling >= temperature_floor,
          "temperature_ceiling", temperature_ceiling, "must be >= temperature_floor");
  require(std::isfinite(fixed_temperature) && fixed_temperature > 0, "fixed_temperature",
          fixed_temperature, "must be > 0");
  require(std::isfinite(local_spread) && local_spread >= 0, "local_spread", local_spread, "must be >= 0");
  require(replay_capacity >= 1, "replay_capacity", static_cast<double>(replay_capacity), "must be >= 1");
  require(std::isfinite(replay_half_life) && replay_half_life > 0, "replay_half_life",
          replay_half_life, "must be > 0");
  require(std::isfinite(replay_scale) && replay_scale > 0, "replay_scale", replay_scale, "must be > 0");
  require(replay_min <= replay_max, "replay_min", static_cast<double>(replay_min),
          "must be <= replay_max");
  require(architecture_interval >= 1, "architecture_interval",
          static_cast<double>(architecture_interval), "must be >= 1");
  require(std::isfinite(spsa_gain) && spsa_gain > 0, "spsa_gain", spsa_gain, "must be > 0");
  require(std::isfinite(spsa_perturbation) && spsa_perturbation >= 1, "spsa_perturbation",
          spsa_perturbation, "must be >= 1 (units of neurons and wires)");
  require(spsa_sample >= 2, "spsa_sample", static_cast<double>(spsa_sample), "must be >= 2");
  require(spsa_epochs >= 1, "spsa_epochs", static_cast<double>(spsa_epochs), "must be >= 1");
  check_work_bounds(*this);
}

}  // namespace fido
