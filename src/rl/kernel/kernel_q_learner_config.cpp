// KernelQLearnerConfig::validate: every rule, with the field and the bad value in the message.
#include <cmath>
#include <stdexcept>
#include <string>

#include "fido/kernel_q_learner.h"
#include "util/checks.h"

namespace fido {
namespace {

constexpr std::string_view kOwner = "KernelQLearnerConfig";

[[noreturn]] void bad(const std::string& field, const std::string& value, const std::string& rule) {
  util::fail_field(kOwner, field, value, rule);
}

void require(bool ok, const char* field, double value, const char* rule) {
  util::require_field(ok, kOwner, field, value, rule);
}

// A hyperparameter grid: 1 to 16 finite values, each > 0 (or >= 0 where zero is allowed).
void check_grid(const std::vector<double>& grid, const char* field, bool zero_allowed) {
  if (grid.empty() || grid.size() > 16) {
    bad(field, std::to_string(grid.size()) + " values", "must hold 1 to 16 values");
  }
  for (std::size_t i = 0; i < grid.size(); ++i) {
    const double v = grid[i];
    if (!std::isfinite(v) || v < 0 || (!zero_allowed && v == 0) || v > 1e6) {
      bad(std::string(field) + "[" + std::to_string(i) + "]", std::to_string(v),
          zero_allowed ? "must be finite, >= 0 and <= 1e6" : "must be finite, > 0 and <= 1e6");
    }
  }
}

}  // namespace

void KernelQLearnerConfig::validate() const {
  require(state_dims > 0 && state_dims <= 1024, "state_dims", static_cast<double>(state_dims),
          "must be in [1, 1024]");
  util::check_action_box(kOwner, action_min, action_max, kKernelMaxActionDims);
  static_assert(kKernelMaxMemory == 1024, "the messages below name the bound");
  require(memory_capacity >= 2 && memory_capacity <= kKernelMaxMemory, "memory_capacity",
          static_cast<double>(memory_capacity), "must be in [2, 1024]");
  require(discount >= 0 && discount < 1, "discount", discount, "must be in [0, 1)");
  require(targets_per_reward <= memory_capacity, "targets_per_reward",
          static_cast<double>(targets_per_reward), "must be <= memory_capacity");
  check_grid(state_length_scales, "state_length_scales", false);
  check_grid(action_length_scales, "action_length_scales", false);
  check_grid(linear_weights, "linear_weights", true);
  check_grid(noise_variances, "noise_variances", false);
  check_grid(shared_action_weights, "shared_action_weights", true);
  check_grid(local_variance_scales, "local_variance_scales", false);
  for (std::size_t i = 0; i < noise_variances.size(); ++i) {
    if (noise_variances[i] < 1e-6) {
      bad("noise_variances[" + std::to_string(i) + "]", std::to_string(noise_variances[i]),
          "must be >= 1e-6 (it keeps the kernel matrix well conditioned)");
    }
  }
  if (state_degrees.empty() || state_degrees.size() > 4) {
    bad("state_degrees", std::to_string(state_degrees.size()) + " values", "must hold 1 to 4 values");
  }
  for (std::size_t i = 0; i < state_degrees.size(); ++i) {
    if (state_degrees[i] < 1 || state_degrees[i] > 4) {
      bad("state_degrees[" + std::to_string(i) + "]", std::to_string(state_degrees[i]), "must be in [1, 4]");
    }
  }
  require(std::isfinite(state_length_prior) && state_length_prior > 0 && state_length_prior <= 1e6,
          "state_length_prior", state_length_prior, "must be finite and in (0, 1e6]");
  require(std::isfinite(state_length_prior_width) && state_length_prior_width >= 0 &&
              state_length_prior_width <= 100,
          "state_length_prior_width", state_length_prior_width, "must be in [0, 100]");
  require(std::isfinite(local_variance) && local_variance >= 0 && local_variance <= 1e6, "local_variance",
          local_variance, "must be in [0, 1e6]");
  require(std::isfinite(local_variance_prior_width) && local_variance_prior_width >= 0 &&
              local_variance_prior_width <= 100,
          "local_variance_prior_width", local_variance_prior_width, "must be in [0, 100]");
  require(pure_action_weight >= 0 && pure_action_weight <= 1, "pure_action_weight", pure_action_weight,
          "must be in [0, 1]");
  std::size_t corners = 1;
  for (std::size_t d = 0; d < action_min.size(); ++d) corners *= 2;
  require(search_points >= corners && search_points <= 65536, "search_points",
          static_cast<double>(search_points), "must be in [2^action_dims, 65536]");
  // One choose_action() scores every grid point against the whole memory (a triangular solve
  // each): bound that work, so that no config (a corrupted model file's, say) makes a call run for
  // minutes.
  const double search_work = static_cast<double>(search_points) * static_cast<double>(memory_capacity) *
                             static_cast<double>(memory_capacity);
  if (search_work > 1e8) {
    bad("search_points", std::to_string(search_points),
        "with memory_capacity, one choose_action() would do more than 1e8 kernel steps");
  }
  require(action_length_hold_points <= kKernelMaxMemory, "action_length_hold_points",
          static_cast<double>(action_length_hold_points), "must be in [0, 1024]");
  require(std::isfinite(exploration) && exploration >= 0 && exploration <= 1e3, "exploration", exploration,
          "must be in [0, 1000]");
  require(change_window < memory_capacity && change_window <= 64, "change_window",
          static_cast<double>(change_window), "must be < memory_capacity and <= 64");
  require(std::isfinite(change_threshold) && change_threshold > 0 && change_threshold <= 1e6,
          "change_threshold", change_threshold, "must be in (0, 1e6]");
  // Whether any kernel term is left.
  bool global = false;
  for (double c : linear_weights) global = global || c > 0;
  for (double w : shared_action_weights) global = global || w > 0;
  if (local_variance == 0 && !global) {
    bad("local_variance", "0", "with every linear and shared action weight 0 the kernel would be zero");
  }
}

KernelQLearnerConfig live_training_config(KernelQLearnerConfig config) {
  config.local_variance_scales = {0.1, 0.3, 1.0, 3.0};
  return config;
}

}  // namespace fido
