// What a viewer draws of Thing Three (thing_three.h): the arm's pose, its sonar beams and what its
// task puts on the table. The arm tasks have no 2-D World (world.h is a wheeled robot's floor), so
// Task::arm_scene() fills one of these instead of returning a World.
#pragma once

#include <array>
#include <cstddef>
#include <optional>
#include <vector>

#include "fido/sim/thing_three.h"

namespace fido::sim {

struct ArmScene {
  ThingThreeConfig config;      // the arm's dimensions and its sonars' geometry
  ArmJoints joints{};           // rad: where the servos are (exact, not the noisy reading)
  ArmPoints points;             // px, world frame: forward_kinematics of `joints`
  std::array<double, 2> sonar{};  // px: the [left, right] ranges read now
  ArmBall ball;                 // ping-pong's ball; present = false for none
  // draw-square: the square's corners on the table in the order the pen should visit them, the
  // one the pen is at, and the pen's recent path (the waypoints it went to, oldest first).
  std::vector<Vec3> waypoints;
  std::optional<std::size_t> waypoint;
  std::vector<Vec3> pen;
};

// Fills the arm's part of `scene` (config, joints, points, sonar, ball) from `arm`, leaving the
// task's part (waypoints, waypoint, pen) as it is. Reuses the scene's storage.
void describe_arm(const ThingThree& arm, ArmScene& scene);

}  // namespace fido::sim
