// Plane geometry for the simulator: vectors, poses and angles.
//
// Units everywhere in fido::sim: distances in simulator pixels (px), time in steps, angles in
// radians measured counter-clockwise from +x. The world frame has y pointing up.
#pragma once

#include <cmath>

namespace fido::sim {

inline constexpr double kPi = 3.141592653589793;

struct Vec2 {
  double x = 0.0;  // px
  double y = 0.0;  // px

  friend Vec2 operator+(Vec2 a, Vec2 b) { return {a.x + b.x, a.y + b.y}; }
  friend Vec2 operator-(Vec2 a, Vec2 b) { return {a.x - b.x, a.y - b.y}; }
  friend Vec2 operator*(double k, Vec2 a) { return {k * a.x, k * a.y}; }
  friend Vec2 operator*(Vec2 a, double k) { return {k * a.x, k * a.y}; }
  friend bool operator==(Vec2, Vec2) = default;
  Vec2& operator+=(Vec2 b) {
    x += b.x;
    y += b.y;
    return *this;
  }
};

inline double dot(Vec2 a, Vec2 b) { return a.x * b.x + a.y * b.y; }
// z component of the 3-D cross product: > 0 when b is counter-clockwise from a.
inline double cross(Vec2 a, Vec2 b) { return a.x * b.y - a.y * b.x; }
inline double norm(Vec2 a) { return std::hypot(a.x, a.y); }
// The unit vector at `angle` from +x.
inline Vec2 unit(double angle) { return {std::cos(angle), std::sin(angle)}; }
// `a` rotated counter-clockwise by `angle`.
inline Vec2 rotate(Vec2 a, double angle) {
  const double c = std::cos(angle), s = std::sin(angle);
  return {c * a.x - s * a.y, s * a.x + c * a.y};
}

// `angle` wrapped into (-pi, pi].
inline double wrap_angle(double angle) {
  double a = std::remainder(angle, 2.0 * kPi);  // [-pi, pi]
  if (a <= -kPi) a += 2.0 * kPi;
  return a;
}

// A rigid body's place in the world frame.
struct Pose {
  Vec2 position;         // px
  double heading = 0.0;  // rad, direction of the body's forward (+x body) axis

  friend bool operator==(const Pose&, const Pose&) = default;
};

// `world_point` in the body frame of `pose`: x forward, y to the left.
inline Vec2 to_body_frame(const Pose& pose, Vec2 world_point) {
  return rotate(world_point - pose.position, -pose.heading);
}

}  // namespace fido::sim
