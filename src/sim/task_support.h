// Pieces the benchmark tasks share: action checks, placements, and the per-task constants of
// docs/benchmark.md that more than one task uses. Internal to src/sim/.
#pragma once

#include <array>
#include <cstdint>
#include <cstddef>
#include <span>
#include <string>
#include <vector>

#include "fido/rng.h"
#include "fido/sim/geometry.h"
#include "fido/sim/motors.h"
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
// kReachDistance (docs/benchmark.md placements for float and drive).
Vec2 draw_target(Rng& rng, Vec2 centre);
// A heading uniform in (-pi, pi].
double draw_heading(Rng& rng);

// The placement predicates' rule: true when succeeds(i) holds for at least `needed` of
// i = 0 .. count - 1. Stops as soon as the answer is known, in either direction.
template <class Succeeds>
bool enough_successes(std::size_t count, std::size_t needed, const Succeeds& succeeds) {
  std::size_t successes = 0;
  for (std::size_t i = 0; i < count; ++i) {
    if (succeeds(i)) ++successes;
    if (successes >= needed) return true;
    if (i + 1 - successes > count - needed) return false;
  }
  return successes >= needed;
}

// A seed for stream `stream` of a run's `seed`, unrelated to the seed itself (a robot is built
// from the seed; its placements come from another stream).
inline std::uint64_t stream_seed(std::uint64_t seed, std::uint64_t stream) {
  return seed ^ (0x9E3779B97F4A7C15ULL * (stream + 1));
}

// Throws std::invalid_argument "<task> <what>: the position is not finite" unless both
// coordinates of `position` are finite: the check of every move_object.
void require_finite_position(Vec2 position, const std::string& task, const char* what);
// Moves world.target to `position` mid-trial (float, drive). Throws std::invalid_argument naming
// `task` for a non-finite position, leaving the world unchanged.
void move_target(World& world, Vec2 position, const std::string& task);
// The robot's distance to the target.
double target_distance(const World& world);

// Which of `motors` are plugged in, for SceneView::wheels_plugged.
std::vector<bool> plugged(const Motors& motors);
// A view of `radius` px around the robot, with the kiwi body's wheels and what may be dragged.
SceneView kiwi_view(const World& world, const Motors& motors, double radius,
                    std::vector<std::string> draggable);
// Moves world.ball to `position` mid-trial. Throws std::invalid_argument naming `task` for a
// non-finite position, leaving the world unchanged.
void move_ball(World& world, Vec2 position, const std::string& task);

}  // namespace fido::sim::detail
