// "Thing One" (the paper's §4.2.1): a two-wheeled differential-drive robot with an ambient light
// sensor, an inertial measurement unit and a microphone. Units: 1 px = 1 mm, time in control
// steps (one action each). Its motors have the imperfections of motors.h, on by default.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>

#include "fido/rng.h"
#include "fido/sim/geometry.h"
#include "fido/sim/motors.h"
#include "fido/sim/world.h"

namespace fido::sim {

struct ThingOneConfig {
  double max_speed = 30.0;   // px/step of a wheel driven at 1 (30 mm per step)
  double wheelbase = 100.0;  // px between the wheels
  MotorImperfections motors;
  double light_noise = 0.02;         // std. dev. of the light reading, light units (0 to 1)
  double gyro_noise = 0.005;         // std. dev. of the yaw rate, rad/step
  double acceleration_noise = 0.5;   // std. dev. of the forward acceleration, px/step²
  double microphone_noise = 0.02;    // std. dev. of the microphone level
  double motor_sound = 0.5;          // microphone level the motors add at full effort

  // Throws std::invalid_argument naming the field and the bad value.
  void validate() const;
};

// What Thing One's sensors read after a step, noise included.
struct ThingOneReading {
  double light = 0.0;                 // light_intensity() of the world (sensors.h)
  double yaw_rate = 0.0;              // rad/step over the last step, counter-clockwise positive
  double forward_acceleration = 0.0;  // px/step², along the heading, over the last step
  double microphone = 0.0;            // microphone_level() of the world + motor_sound · effort
};

class ThingOne {
 public:
  static constexpr std::size_t kMotors = 2;  // [left, right]

  // The motor gains and the sensor noise are drawn from `seed`. Throws std::invalid_argument for
  // a bad config. The robot starts at the origin facing +x, at rest.
  ThingOne(const ThingOneConfig& config, std::uint64_t seed);

  const ThingOneConfig& config() const { return config_; }
  // The world around the robot (light and sound sources, the target); the robot's pose and
  // motion in it are this class's to change, through place() and step().
  World& world() { return world_; }
  const World& world() const { return world_; }
  Motors& motors() { return motors_; }
  const Motors& motors() const { return motors_; }

  // Places the robot at `pose`, at rest with its motors stopped, and reads the sensors.
  void place(const Pose& pose);
  // Drives [left, right] (Motors::command's contract) for one step of motors().config()
  // .ticks_per_step ticks, each wheel at max_speed · drive, then reads the sensors.
  void step(std::span<const double> commands);
  // The sensors as read after the last place() or step().
  const ThingOneReading& reading() const { return reading_; }
  // The same readings without noise.
  ThingOneReading exact_reading() const;
  // Restarts the sensor noise from `seed` (an evaluation replays its own noise).
  void reseed_noise(std::uint64_t seed) { noise_.reseed(seed); }

 private:
  // The readings now, with noise drawn from `noise` (nullptr: exact).
  ThingOneReading read(Rng* noise) const;

  ThingOneConfig config_;
  Rng noise_;
  Motors motors_;
  World world_;
  ThingOneReading reading_;
};

}  // namespace fido::sim
