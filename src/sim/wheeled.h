// What Thing One and Thing Two share: one control step of a wheeled body through its imperfect
// motors, and the motion the IMU reads. Internal to src/sim/.
#pragma once

#include <array>
#include <cstddef>
#include <span>

#include "fido/sim/geometry.h"
#include "fido/sim/kinematics.h"
#include "fido/sim/motors.h"
#include "fido/sim/world.h"

namespace fido::sim::detail {

// Places the robot at `pose` (heading wrapped), at rest: no motion, the trail restarted, the
// motors stopped.
void place_at_rest(World& world, Motors& motors, const Pose& pose);

// Passes one step's commands to the motors (Motors::command's contract: throws before changing
// anything) and records them, clamped to [-1, 1], in world.outputs.motors.
void command_motors(World& world, Motors& motors, std::span<const double> commands);

// Sets world.robot to `after` and world.motion to the motion from `before` to it over one step
// (velocity, its change since the last step, turn), and records the trail.
void record_motion(World& world, const Pose& before, const Pose& after);

// One control step: for each of the motors' ticks_per_step ticks, rim speeds
// max_speed · drive / ticks_per_step px per tick give a twist by `twist_of`, integrated exactly
// (integrate_twist); then record_motion().
template <std::size_t N, class TwistOf>
void step_wheels(World& world, const Motors& motors, double max_speed, const TwistOf& twist_of) {
  const std::size_t ticks = motors.config().ticks_per_step;
  const double per_tick = max_speed / static_cast<double>(ticks);
  const Pose before = world.robot;
  Pose pose = before;
  for (std::size_t t = 0; t < ticks; ++t) {
    std::array<double, N> speeds{};
    for (std::size_t i = 0; i < N; ++i) speeds[i] = per_tick * motors.drive(i, t);
    pose = integrate_twist(pose, twist_of(speeds));
  }
  record_motion(world, before, pose);
}

}  // namespace fido::sim::detail
