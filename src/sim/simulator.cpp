#include "fido/sim/simulator.h"

#include <cmath>
#include <stdexcept>
#include <string>

#include "wheeled.h"

namespace fido::sim {

Simulator::Simulator(const SimulatorConfig& config, std::uint64_t seed)
    : config_(config), body_(config.body), rng_(seed) {
  if (!(config.sensor_noise >= 0 && std::isfinite(config.sensor_noise))) {
    throw std::invalid_argument("SimulatorConfig.sensor_noise = " +
                                std::to_string(config.sensor_noise) + ": must be >= 0");
  }
  world_.outputs.motors.assign(body_.motor_count(), 0.0);
}

void Simulator::step(std::span<const double> motors) {
  const Pose before = world_.robot;
  const Pose after = body_.step(before, motors);  // validates motors first
  world_.outputs.motors.assign(motors.begin(), motors.end());
  for (double& m : world_.outputs.motors) m = std::fmax(-1.0, std::fmin(1.0, m));
  detail::record_motion(world_, before, after);
}

void Simulator::place_robot(const Pose& pose) {
  world_.robot = {pose.position, wrap_angle(pose.heading)};
  world_.motion = {};
  world_.trail.clear();
  body_.stop();
}

SensorReadings Simulator::sense() {
  SensorReadings r = read_sensors(world_);
  const double sigma = config_.sensor_noise;
  if (sigma == 0.0) return r;
  // A fixed order of draws keeps runs reproducible.
  auto noisy = [&](double& value) { value += sigma * rng_.normal(); };
  noisy(r.light);
  noisy(r.infrared);
  noisy(r.microphone);
  noisy(r.imu.acceleration.x);
  noisy(r.imu.acceleration.y);
  noisy(r.imu.gyro);
  noisy(r.imu.compass);
  r.imu.compass = wrap_angle(r.imu.compass);
  if (world_.beacon.present) {
    noisy(r.beacon.x);
    noisy(r.beacon.y);
  }
  if (world_.line.present) {
    noisy(r.line.signed_distance);
    r.line.side = (r.line.signed_distance > 0) - (r.line.signed_distance < 0);
    r.line.distance = std::abs(r.line.signed_distance);
    noisy(r.line.relative_heading);
    r.line.relative_heading = wrap_angle(r.line.relative_heading);
  }
  if (world_.ball.present) {
    noisy(r.ball.horizontal);
    noisy(r.ball.vertical);
  }
  return r;
}

}  // namespace fido::sim
