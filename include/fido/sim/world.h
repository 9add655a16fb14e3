// The simulated world: the robot's pose and recent motion, the objects around it, and what the
// robot's outputs are doing. A plain struct: a user (or a taskmaster) moves, adds and removes
// objects at run time by writing its fields; the sensors (sensors.h) read it.
#pragma once

#include <cstddef>
#include <vector>

#include "fido/sim/geometry.h"

namespace fido::sim {

// A point emitter (light bulb, infrared emitter, sound source, radio beacon) read by the inverse
// square law with saturation near the source:
//   reading(d) = strength · (reference_distance / max(d, reference_distance))²
// so the reading is `strength` within reference_distance and falls off as 1/d² beyond it.
struct PointSource {
  Vec2 position;
  double strength = 1.0;             // reading at or inside reference_distance
  double reference_distance = 50.0;  // px; > 0
  bool present = false;
};

// A goal point the robot should reach (float, drive).
struct Target {
  Vec2 position;
  double radius = 60.0;  // px; "reached" when the robot is within it
  bool present = false;
};

// An infinite straight line through `point` along `direction` (line following).
struct Line {
  Vec2 point;
  double direction = 0.0;  // rad
  bool present = false;
};

struct Ball {
  Vec2 position;
  double radius = 20.0;  // px
  bool present = false;
};

// Red, green and blue intensities, each in [0, 1].
struct Rgb {
  double r = 0.0, g = 0.0, b = 0.0;
};

struct Buzzer {
  double tone_hz = 440.0;
  double volume = 0.0;  // [0, 1]; 0 = silent
};

// What the robot last commanded.
struct Outputs {
  std::vector<double> motors;  // the body's motor commands, each in [-1, 1]
  Rgb led;
  Buzzer buzzer;
};

// The robot's motion over the last step, for the IMU.
struct Motion {
  Vec2 velocity;      // px/step, world frame: displacement over the last step
  Vec2 acceleration;  // px/step², world frame: change of velocity over the last step
  double turn = 0.0;  // rad/step, heading change over the last step
};

struct World {
  Pose robot;
  Motion motion;

  Target target;
  PointSource beacon;    // radio beacon (paper §4.1), read on two axes
  PointSource light;     // visible light
  PointSource infrared;  // infrared light
  PointSource sound;     // heard by the microphone
  double ambient_light = 0.0;
  double ambient_infrared = 0.0;
  double ambient_sound = 0.0;
  Line line;
  Ball ball;

  Outputs outputs;

  // The robot's recent positions, oldest first, at most trail_capacity of them.
  std::vector<Vec2> trail;
  std::size_t trail_capacity = 500;

  // Appends the robot's position to the trail, dropping the oldest beyond trail_capacity.
  void record_trail();
};

}  // namespace fido::sim
