#include "fido/sim/sensors.h"

#include <algorithm>
#include <cmath>

namespace fido::sim {

double source_reading(const PointSource& source, Vec2 at) {
  if (!source.present) return 0.0;
  const double d = std::max(norm(at - source.position), source.reference_distance);
  const double ratio = source.reference_distance / d;
  return source.strength * ratio * ratio;
}

double light_intensity(const World& world) {
  return world.ambient_light + source_reading(world.light, world.robot.position);
}

double infrared_intensity(const World& world) {
  return world.ambient_infrared + source_reading(world.infrared, world.robot.position);
}

double microphone_level(const World& world) {
  return world.ambient_sound + source_reading(world.sound, world.robot.position) +
         world.outputs.buzzer.volume;
}

ImuReading read_imu(const World& world) {
  return {rotate(world.motion.acceleration, -world.robot.heading), world.motion.turn,
          wrap_angle(world.robot.heading)};
}

BeaconReading read_beacon(const World& world) {
  if (!world.beacon.present) return {};
  const Vec2 local = to_body_frame(world.robot, world.beacon.position);
  const double d = norm(local);
  if (d == 0.0) return {};
  const double strength = source_reading(world.beacon, world.robot.position);
  return {strength * local.x / d, strength * local.y / d};
}

double line_signed_distance(const Line& line, Vec2 p) {
  return cross(unit(line.direction), p - line.point);
}

LineReading read_line(const World& world) {
  if (!world.line.present) return {};
  const double s = line_signed_distance(world.line, world.robot.position);
  return {s, (s > 0) - (s < 0), std::abs(s), wrap_angle(world.robot.heading - world.line.direction)};
}

BallReading read_ball(const World& world) {
  if (!world.ball.present) return {};
  const Vec2 local = to_body_frame(world.robot, world.ball.position);
  return {local.y, local.x, true};
}

Vec2 target_bearing(const Pose& robot, Vec2 target) {
  const Vec2 local = to_body_frame(robot, target);
  const double d = norm(local);
  if (d == 0.0) return {1.0, 0.0};
  return {local.x / d, local.y / d};
}

SensorReadings read_sensors(const World& world) {
  return {light_intensity(world), infrared_intensity(world), microphone_level(world),
          read_imu(world),        read_beacon(world),        read_line(world),
          read_ball(world)};
}

}  // namespace fido::sim
