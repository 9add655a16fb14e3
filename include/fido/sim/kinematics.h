// Ideal kinematics of the three robot bodies (Dudek & Jenkin 2000, ch. 3): pure functions from
// wheel or axis speeds to motion over one step. The benchmark tasks use these directly; Body
// (body.h) adds acceleration limits and friction for interactive use.
#pragma once

#include <array>

#include "fido/sim/geometry.h"

namespace fido::sim {

// A body-frame velocity held constant over one step.
struct Twist {
  double forward = 0.0;  // px/step along the body's heading
  double left = 0.0;     // px/step to the body's left
  double turn = 0.0;     // rad/step, counter-clockwise
};

// The pose after moving with `twist` for one step, integrated exactly (the path is a circular arc
// when turn != 0; the straight-line limit is taken smoothly as turn -> 0).
Pose integrate_twist(const Pose& pose, const Twist& twist);

// Holonomic point robot: position += velocity (world frame, px/step); the heading is unchanged.
Pose holonomic_step(const Pose& pose, Vec2 velocity);

// Differential drive (docs/benchmark.md): wheel speeds vl, vr in px/step, wheels `wheelbase` px
// apart. forward = (vl + vr) / 2, turn = (vr - vl) / wheelbase.
Twist differential_twist(double left_speed, double right_speed, double wheelbase);
Pose differential_step(const Pose& pose, double left_speed, double right_speed, double wheelbase);

// Three-wheel "kiwi" drive: Swedish (omni) wheels at kKiwiWheelAngles around the centre, each
// `radius` px from it, rolling tangentially (counter-clockwise positive). Wheel i's rim speed is
//   u_i = -sin(a_i)·forward + cos(a_i)·left + radius·turn.
inline constexpr std::array<double, 3> kKiwiWheelAngles = {0.0, 2.0 * kPi / 3.0, 4.0 * kPi / 3.0};
// Wheel rim speeds (px/step) that produce `twist`.
std::array<double, 3> kiwi_inverse(const Twist& twist, double radius);
// The twist that wheel rim speeds (px/step) produce; kiwi_forward(kiwi_inverse(t)) == t.
Twist kiwi_forward(const std::array<double, 3>& wheel_speeds, double radius);

}  // namespace fido::sim
