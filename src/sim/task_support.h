// Pieces the benchmark tasks share: action checks, placements, and the per-task constants of
// BENCHMARK.md that more than one task uses. Internal to src/sim/.
#pragma once

#include <array>
#include <cstddef>
#include <span>
#include <string>
#include <vector>

#include "fido/rng.h"
#include "fido/sim/geometry.h"
#include "fido/sim/task.h"
#include "fido/sim/world.h"

namespace fido::sim::detail {

inline constexpr double kPlacementRadius = 768.0;  // px: targets lie in this disc
inline constexpr double kReachDistance = 60.0;     // px: a trial ends at d <= this

TaskSpec make_spec(std::string name, std::size_t state_dims, std::vector<double> action_min,
                   std::vector<double> action_max);

// Copies `action` into `out` (spec.action_min.size() values), clamped into spec's box. Throws
// std::invalid_argument naming `caller` when the size is not the box's or a value is not finite.
void check_action(std::span<const double> action, const TaskSpec& spec, const char* caller,
                  double* out);

template <std::size_t N>
void checked_action(std::span<const double> action, const TaskSpec& spec, const char* caller,
                    std::array<double, N>& out) {
  check_action(action, spec, caller, out.data());
}

// A target uniform in the disc of kPlacementRadius around `centre`, redrawn while closer than
// kReachDistance (BENCHMARK.md placements for float and drive).
Vec2 draw_target(Rng& rng, Vec2 centre);
// A heading uniform in (-pi, pi].
double draw_heading(Rng& rng);

// Moves world.target to `position` mid-trial (float, drive). Throws std::invalid_argument naming
// `task` for a non-finite position, leaving the world unchanged.
void move_target(World& world, Vec2 position, const std::string& task);
// The robot's distance to the target.
double target_distance(const World& world);

}  // namespace fido::sim::detail
