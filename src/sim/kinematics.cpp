#include "fido/sim/kinematics.h"

#include <cmath>

namespace fido::sim {
namespace {

// sin(x)/x, accurate near 0.
double sinc(double x) {
  if (std::abs(x) < 1e-4) return 1.0 - x * x / 6.0;
  return std::sin(x) / x;
}

}  // namespace

// With the body velocity (f, l) constant in the body frame and heading θ + ω·t, the world
// displacement is ∫₀¹ R(θ + ω·t)·(f, l) dt = sinc(ω/2)·R(θ + ω/2)·(f, l): the chord of the arc.
// sinc → 1 as ω → 0 gives the straight line without a special case.
Pose integrate_twist(const Pose& pose, const Twist& twist) {
  const double k = sinc(0.5 * twist.turn);
  const Vec2 chord = rotate({twist.forward, twist.left}, pose.heading + 0.5 * twist.turn);
  return {pose.position + k * chord, wrap_angle(pose.heading + twist.turn)};
}

Pose holonomic_step(const Pose& pose, Vec2 velocity) {
  return {pose.position + velocity, pose.heading};
}

Twist differential_twist(double left_speed, double right_speed, double wheelbase) {
  return {0.5 * (left_speed + right_speed), 0.0, (right_speed - left_speed) / wheelbase};
}

Pose differential_step(const Pose& pose, double left_speed, double right_speed, double wheelbase) {
  return integrate_twist(pose, differential_twist(left_speed, right_speed, wheelbase));
}

std::array<double, 3> kiwi_inverse(const Twist& twist, double radius) {
  std::array<double, 3> speeds{};
  for (std::size_t i = 0; i < 3; ++i) {
    const double a = kKiwiWheelAngles[i];
    speeds[i] = -std::sin(a) * twist.forward + std::cos(a) * twist.left + radius * twist.turn;
  }
  return speeds;
}

// With wheels 120° apart, Σ sin² a_i = Σ cos² a_i = 3/2 and Σ sin a_i = Σ cos a_i =
// Σ sin a_i cos a_i = 0, so the inverse of kiwi_inverse's matrix is its transpose scaled.
Twist kiwi_forward(const std::array<double, 3>& wheel_speeds, double radius) {
  Twist twist;
  for (std::size_t i = 0; i < 3; ++i) {
    const double a = kKiwiWheelAngles[i];
    twist.forward += -std::sin(a) * wheel_speeds[i] * (2.0 / 3.0);
    twist.left += std::cos(a) * wheel_speeds[i] * (2.0 / 3.0);
    twist.turn += wheel_speeds[i] / (3.0 * radius);
  }
  return twist;
}

}  // namespace fido::sim
