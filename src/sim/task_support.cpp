#include "task_support.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <utility>

#include "fido/sim/kinematics.h"

namespace fido::sim::detail {

TaskSpec make_spec(std::string name, std::size_t state_dims, std::vector<double> action_min,
                   std::vector<double> action_max) {
  TaskSpec spec;
  spec.name = std::move(name);
  spec.state_dims = state_dims;
  spec.action_min = std::move(action_min);
  spec.action_max = std::move(action_max);
  return spec;
}

void check_action(std::span<const double> action, const TaskSpec& spec, const char* caller,
                  double* out) {
  const std::size_t n = spec.action_min.size();
  if (action.size() != n) {
    throw std::invalid_argument(spec.name + " " + caller + ": expected an action of " +
                                std::to_string(n) + " values, got " +
                                std::to_string(action.size()));
  }
  for (std::size_t i = 0; i < n; ++i) {
    if (!std::isfinite(action[i])) {
      throw std::invalid_argument(spec.name + " " + caller + ": action[" + std::to_string(i) +
                                  "] is not finite");
    }
  }
  for (std::size_t i = 0; i < n; ++i) {
    out[i] = std::clamp(action[i], spec.action_min[i], spec.action_max[i]);
  }
}

Vec2 draw_target(Rng& rng, Vec2 centre) {
  for (;;) {
    const double r = kPlacementRadius * std::sqrt(rng.uniform());
    const double angle = 2.0 * kPi * rng.uniform();
    if (r >= kReachDistance) return centre + r * unit(angle);
  }
}

double draw_heading(Rng& rng) { return kPi - 2.0 * kPi * rng.uniform(); }

void require_finite_position(Vec2 position, const std::string& task, const char* what) {
  if (!std::isfinite(position.x) || !std::isfinite(position.y)) {
    throw std::invalid_argument(task + " " + what + ": the position is not finite");
  }
}

void move_target(World& world, Vec2 position, const std::string& task) {
  require_finite_position(position, task, "move_target");
  world.target.position = position;
}

double target_distance(const World& world) {
  return norm(world.target.position - world.robot.position);
}

std::vector<bool> plugged(const Motors& motors) {
  std::vector<bool> out(motors.count());
  for (std::size_t i = 0; i < out.size(); ++i) out[i] = motors.plugged(i);
  return out;
}

SceneView kiwi_view(const World& world, const Motors& motors, double radius,
                    std::vector<std::string> draggable) {
  SceneView view;
  view.centre = world.robot.position;
  view.radius = radius;
  view.wheel_angles.assign(kKiwiWheelAngles.begin(), kKiwiWheelAngles.end());
  view.wheels_plugged = plugged(motors);
  view.draggable = std::move(draggable);
  return view;
}

void move_ball(World& world, Vec2 position, const std::string& task) {
  require_finite_position(position, task, "move_ball");
  world.ball.position = position;
}

}  // namespace fido::sim::detail
