// "Thing Two" (the paper's §4.2.2): a three-wheeled holonomic ("kiwi") robot, Swedish wheels at
// kKiwiWheelAngles (kinematics.h), with a line sensor, a ZX gesture sensor, an RGB colour sensor
// and an inertial measurement unit. Units: 1 px = 1 mm, time in control steps (one action each).
// Its motors have the imperfections of motors.h, on by default.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>

#include "fido/rng.h"
#include "fido/sim/geometry.h"
#include "fido/sim/motors.h"
#include "fido/sim/world.h"

namespace fido::sim {

struct ThingTwoConfig {
  double max_speed = 30.0;  // px/step rim speed of a wheel driven at 1
  double radius = 60.0;     // px from the centre to each wheel
  MotorImperfections motors;
  // Line sensor: an infrared array under the centre that tells only which side the line is on.
  double line_half_width = 10.0;  // px: |offset| <= this reads 0, "on the line"
  double line_noise = 2.0;        // std. dev. of the offset the array sees, px
  // ZX gesture sensor at the front edge (radius px ahead of the centre), looking forward.
  double zx_range = 240.0;   // px: the farthest object it reports
  double zx_half_fov = 0.6;  // rad: half its field of view
  double zx_noise = 3.0;     // std. dev. of x and z, px
  // RGB colour sensor, looking at the floor under the centre.
  Rgb floor_colour = {0.80, 0.78, 0.72};
  Rgb line_colour = {0.05, 0.05, 0.06};
  double colour_noise = 0.02;  // std. dev. of each channel
  // Inertial measurement unit.
  double gyro_noise = 0.005;        // std. dev. of the yaw rate, rad/step
  double acceleration_noise = 0.5;  // std. dev. of each acceleration axis, px/step²

  // Throws std::invalid_argument naming the field and the bad value.
  void validate() const;
};

// The ZX sensor's report: the ball's position in the sensor's frame, or no object.
struct ZxReading {
  bool object = false;  // false: nothing within range and field of view (x = z = 0)
  double x = 0.0;       // px, to the sensor's left
  double z = 0.0;       // px, ahead of the sensor
};

// What Thing Two's sensors read after a step, noise included.
struct ThingTwoReading {
  // -1: the robot is left of the line (seen along the line's direction), 0: on it, +1: right.
  int line = 0;
  ZxReading zx;
  Rgb colour;
  double yaw_rate = 0.0;  // rad/step over the last step
  Vec2 acceleration;      // px/step², body frame (x forward, y left), over the last step
};

class ThingTwo {
 public:
  static constexpr std::size_t kMotors = 3;  // wheels at kKiwiWheelAngles

  // The motor gains and the sensor noise are drawn from `seed`. Throws std::invalid_argument for
  // a bad config. The robot starts at the origin facing +x, at rest.
  ThingTwo(const ThingTwoConfig& config, std::uint64_t seed);

  const ThingTwoConfig& config() const { return config_; }
  // The world around the robot (the line, the ball); the robot's pose and motion in it are this
  // class's to change, through place() and step().
  World& world() { return world_; }
  const World& world() const { return world_; }
  Motors& motors() { return motors_; }
  const Motors& motors() const { return motors_; }

  // Places the robot at `pose`, at rest with its motors stopped, and reads the sensors.
  void place(const Pose& pose);
  // Drives the three wheels (Motors::command's contract) for one step: each tick, rim speeds
  // max_speed · drive give the twist by kiwi_forward(). An unplugged wheel drives 0 and so holds
  // still along its rolling direction, as an unpowered geared motor does. Then reads the sensors.
  void step(std::span<const double> commands);
  const ThingTwoReading& reading() const { return reading_; }
  ThingTwoReading exact_reading() const;
  void reseed_noise(std::uint64_t seed) { noise_.reseed(seed); }

  // The line sensor's value for a signed offset s from the line (> 0 left of it), as the array
  // reports it: -1, 0 or +1.
  int line_side(double signed_offset) const;
  // The ZX sensor's frame: its position and the robot's heading.
  Pose zx_pose() const;

 private:
  // The readings now, with noise drawn from `noise` (nullptr: exact).
  ThingTwoReading read(Rng* noise) const;

  ThingTwoConfig config_;
  Rng noise_;
  Motors motors_;
  World world_;
  ThingTwoReading reading_;
};

}  // namespace fido::sim
