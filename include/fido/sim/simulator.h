// The interactive simulator: a world, a robot body and seeded sensor noise. Headless and
// deterministic: the same config, seed and commands give the same trajectory and readings.
#pragma once

#include <cstdint>
#include <span>

#include "fido/rng.h"
#include "fido/sim/body.h"
#include "fido/sim/sensors.h"
#include "fido/sim/world.h"

namespace fido::sim {

struct SimulatorConfig {
  BodyConfig body;
  // Standard deviation of Gaussian noise added to every scalar reading by sense(), in that
  // reading's units (the compass is re-wrapped). 0 = exact readings.
  double sensor_noise = 0.0;
};

class Simulator {
 public:
  // Throws std::invalid_argument for a bad config (see BodyConfig; sensor_noise must be >= 0).
  Simulator(const SimulatorConfig& config, std::uint64_t seed);

  World& world() { return world_; }
  const World& world() const { return world_; }
  const Body& body() const { return body_; }

  // Drives the motors (Body::step's contract) for one step: moves the robot, updates the motion
  // the IMU reads, stores the commands in world().outputs.motors and records the trail.
  void step(std::span<const double> motors);
  // Places the robot at `pose`, at rest.
  void place_robot(const Pose& pose);
  // All sensors, with the configured noise drawn from this simulator's Rng.
  SensorReadings sense();

 private:
  SimulatorConfig config_;
  Body body_;
  World world_;
  Rng rng_;
};

}  // namespace fido::sim
