#include "fido/sim/body.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace fido::sim {
namespace {

void require(bool ok, const char* field, double value, const char* rule) {
  if (!ok) {
    throw std::invalid_argument(std::string("BodyConfig.") + field + " = " +
                                std::to_string(value) + ": must be " + rule);
  }
}

}  // namespace

Body::Body(const BodyConfig& config) : config_(config) {
  require(std::isfinite(config.max_speed) && config.max_speed > 0, "max_speed", config.max_speed,
          "> 0");
  require(std::isfinite(config.wheelbase) && config.wheelbase > 0, "wheelbase", config.wheelbase,
          "> 0");
  require(std::isfinite(config.kiwi_radius) && config.kiwi_radius > 0, "kiwi_radius",
          config.kiwi_radius, "> 0");
  require(std::isfinite(config.limits.max_acceleration) && config.limits.max_acceleration >= 0,
          "limits.max_acceleration", config.limits.max_acceleration, ">= 0");
  require(config.limits.friction >= 0 && config.limits.friction < 1, "limits.friction",
          config.limits.friction, "in [0, 1)");
}

std::size_t Body::motor_count() const { return config_.kind == BodyKind::kiwi ? 3 : 2; }

double Body::next_speed(double speed, double command) const {
  const double a = config_.limits.max_acceleration;
  if (a == 0.0) return command;
  const double coasting = speed * (1.0 - config_.limits.friction);
  return coasting + std::clamp(command - coasting, -a, a);
}

Pose Body::step(const Pose& pose, std::span<const double> motors) {
  if (motors.size() != motor_count()) {
    throw std::invalid_argument("Body::step: expected " + std::to_string(motor_count()) +
                                " motor commands, got " + std::to_string(motors.size()));
  }
  for (double m : motors) {
    if (!std::isfinite(m)) throw std::invalid_argument("Body::step: non-finite motor command");
  }
  for (std::size_t i = 0; i < motors.size(); ++i) {
    speeds_[i] = next_speed(speeds_[i], config_.max_speed * std::clamp(motors[i], -1.0, 1.0));
  }
  switch (config_.kind) {
    case BodyKind::holonomic:
      return holonomic_step(pose, {speeds_[0], speeds_[1]});
    case BodyKind::differential:
      return differential_step(pose, speeds_[0], speeds_[1], config_.wheelbase);
    case BodyKind::kiwi:
      return integrate_twist(pose, kiwi_forward(speeds_, config_.kiwi_radius));
  }
  return pose;
}

}  // namespace fido::sim
