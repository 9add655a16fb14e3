// A robot body for the interactive simulator: motor commands in, motion out, with an optional
// first-order acceleration limit and friction. With both off (the default) a Body follows the
// ideal kinematics of kinematics.h exactly, which is the model the benchmark tasks use.
#pragma once

#include <array>
#include <cstddef>
#include <span>

#include "fido/sim/geometry.h"
#include "fido/sim/kinematics.h"

namespace fido::sim {

enum class BodyKind {
  holonomic,     // motors [vx, vy]: world-frame axis velocities; heading fixed
  differential,  // motors [left, right] wheels
  kiwi,          // motors [w0, w1, w2]: wheels at kKiwiWheelAngles
};

// Each actuator (axis or wheel) chases its commanded speed. Per step, first friction removes
// `friction`·speed, then the motor changes the speed toward the command by at most
// `max_acceleration`. With max_acceleration = 0 the speed equals the command at once, so friction
// only acts together with an acceleration limit.
struct MotionLimits {
  double max_acceleration = 0.0;  // px/step² per actuator; 0 = unlimited (ideal)
  double friction = 0.0;          // fraction of speed lost per step, in [0, 1); 0 = none
};

struct BodyConfig {
  BodyKind kind = BodyKind::differential;
  double max_speed = 30.0;    // px/step of an actuator at motor command 1
  double wheelbase = 80.0;    // px between the wheels (differential)
  double kiwi_radius = 40.0;  // px from centre to each wheel (kiwi)
  MotionLimits limits;
};

class Body {
 public:
  // Throws std::invalid_argument naming the field when a value is out of range.
  explicit Body(const BodyConfig& config);

  const BodyConfig& config() const { return config_; }
  // 2 (holonomic, differential) or 3 (kiwi).
  std::size_t motor_count() const;
  // Applies `motors` (each clamped to [-1, 1]) for one step and returns the new pose. Throws
  // std::invalid_argument for a wrong count or a non-finite value, leaving the body unchanged.
  Pose step(const Pose& pose, std::span<const double> motors);
  // The actuators' current speeds, px/step (motor_count() values).
  std::span<const double> actuator_speeds() const { return {speeds_.data(), motor_count()}; }
  // Stops all actuators at once (for example when the robot is picked up and placed).
  void stop() { speeds_ = {}; }

 private:
  double next_speed(double speed, double command) const;

  BodyConfig config_;
  std::array<double, 3> speeds_{};
};

}  // namespace fido::sim
