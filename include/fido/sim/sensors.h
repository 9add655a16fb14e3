// The robot's sensors, computed from the world (world.h). Pure functions: the same world gives
// the same readings. Simulator::sense() (simulator.h) adds optional seeded noise.
#pragma once

#include "fido/sim/geometry.h"
#include "fido/sim/world.h"

namespace fido::sim {

// PointSource's inverse-square law at `at`; 0 when the source is absent.
double source_reading(const PointSource& source, Vec2 at);

// Visible light: ambient_light + the light source's reading at the robot.
double light_intensity(const World& world);
// Infrared: ambient_infrared + the infrared source's reading at the robot.
double infrared_intensity(const World& world);
// Microphone: ambient_sound + the sound source's reading + the robot's own buzzer volume.
double microphone_level(const World& world);

struct ImuReading {
  Vec2 acceleration;     // px/step², body frame (x forward, y left)
  double gyro = 0.0;     // rad/step, turn rate over the last step, counter-clockwise positive
  double compass = 0.0;  // rad in (-pi, pi], the heading
};
ImuReading read_imu(const World& world);

// The radio beacon read by two antennas along the body axes (paper §4.1): the inverse-square
// strength projected on the direction of the beacon, x forward and y left. (0, 0) when the beacon
// is absent or exactly at the robot.
struct BeaconReading {
  double x = 0.0;
  double y = 0.0;
};
BeaconReading read_beacon(const World& world);

// The line sensor. signed_distance > 0 when the robot is to the left of the line's direction.
struct LineReading {
  double signed_distance = 0.0;   // px
  int side = 0;                   // sign of signed_distance: +1 left, -1 right, 0 on the line
  double distance = 0.0;          // px, |signed_distance|
  double relative_heading = 0.0;  // rad in (-pi, pi], heading minus the line's direction
};
// Zeros when the line is absent.
LineReading read_line(const World& world);
// The signed distance of `p` from `line` (> 0 on its left), px.
double line_signed_distance(const Line& line, Vec2 p);

// Where the ball is relative to the robot's heading, as a forward-looking camera would see it.
struct BallReading {
  double horizontal = 0.0;  // px, sideways offset, > 0 to the robot's left
  double vertical = 0.0;    // px, offset along the heading, > 0 ahead
  bool visible = false;     // the ball is present
};
BallReading read_ball(const World& world);

// The unit vector toward the target in the robot's frame, (cos φ, sin φ) for bearing φ; (1, 0)
// when the target is at the robot.
Vec2 target_bearing(const Pose& robot, Vec2 target);

// Every sensor at once.
struct SensorReadings {
  double light = 0.0;
  double infrared = 0.0;
  double microphone = 0.0;
  ImuReading imu;
  BeaconReading beacon;
  LineReading line;
  BallReading ball;
};
SensorReadings read_sensors(const World& world);

}  // namespace fido::sim
