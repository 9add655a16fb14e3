#include "fido/sim/thing_two.h"

#include <cmath>

#include "config_check.h"
#include "fido/sim/kinematics.h"
#include "fido/sim/sensors.h"
#include "wheeled.h"

namespace fido::sim {

void ThingTwoConfig::validate() const {
  constexpr const char* kOwner = "ThingTwoConfig";
  detail::require_positive(kOwner, "max_speed", max_speed);
  detail::require_positive(kOwner, "radius", radius);
  motors.validate(kOwner);
  detail::require_non_negative(kOwner, "line_half_width", line_half_width);
  detail::require_non_negative(kOwner, "line_noise", line_noise);
  detail::require_positive(kOwner, "zx_range", zx_range);
  detail::require_field(zx_half_fov > 0.0 && zx_half_fov < kPi / 2, kOwner, "zx_half_fov",
                        zx_half_fov, "in (0, pi/2)");
  detail::require_non_negative(kOwner, "zx_noise", zx_noise);
  detail::require_non_negative(kOwner, "colour_noise", colour_noise);
  detail::require_non_negative(kOwner, "gyro_noise", gyro_noise);
  detail::require_non_negative(kOwner, "acceleration_noise", acceleration_noise);
}

ThingTwo::ThingTwo(const ThingTwoConfig& config, std::uint64_t seed)
    : config_(detail::validated(config)), noise_(seed), motors_(kMotors, config.motors, noise_) {
  world_.outputs.motors.assign(kMotors, 0.0);
  place({});
}

void ThingTwo::place(const Pose& pose) {
  detail::place_at_rest(world_, motors_, pose);
  reading_ = read(&noise_);
}

void ThingTwo::step(std::span<const double> commands) {
  detail::command_motors(world_, motors_, commands);  // validates first
  detail::step_wheels<kMotors>(world_, motors_, config_.max_speed,
                               [this](const std::array<double, kMotors>& u) {
                                 return kiwi_forward(u, config_.radius);
                               });
  reading_ = read(&noise_);
}

ThingTwoReading ThingTwo::exact_reading() const { return read(nullptr); }

int ThingTwo::line_side(double signed_offset) const {
  if (signed_offset > config_.line_half_width) return -1;
  if (signed_offset < -config_.line_half_width) return 1;
  return 0;
}

Pose ThingTwo::zx_pose() const {
  const Pose& r = world_.robot;
  return {r.position + config_.radius * unit(r.heading), r.heading};
}

ThingTwoReading ThingTwo::read(Rng* noise) const {
  auto add = [noise](double value, double sigma) {
    return noise == nullptr ? value : noisy(value, sigma, *noise);
  };
  ThingTwoReading r;
  // A fixed order of draws keeps runs reproducible.
  double offset = 0.0;
  if (world_.line.present) {
    offset = add(line_signed_distance(world_.line, world_.robot.position), config_.line_noise);
    r.line = line_side(offset);
  }
  if (world_.ball.present) {
    const Vec2 local = to_body_frame(zx_pose(), world_.ball.position);
    const bool in_view = local.x > 0.0 && local.x <= config_.zx_range &&
                         std::abs(std::atan2(local.y, local.x)) <= config_.zx_half_fov;
    if (in_view) r.zx = {true, add(local.y, config_.zx_noise), add(local.x, config_.zx_noise)};
  }
  const bool on_line = world_.line.present && std::abs(offset) <= config_.line_half_width;
  const Rgb seen = on_line ? config_.line_colour : config_.floor_colour;
  r.colour = {add(seen.r, config_.colour_noise), add(seen.g, config_.colour_noise),
              add(seen.b, config_.colour_noise)};
  const ImuReading imu = read_imu(world_);
  r.yaw_rate = add(imu.gyro, config_.gyro_noise);
  r.acceleration = {add(imu.acceleration.x, config_.acceleration_noise),
                    add(imu.acceleration.y, config_.acceleration_noise)};
  return r;
}

}  // namespace fido::sim
