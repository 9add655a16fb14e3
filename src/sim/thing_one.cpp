#include "fido/sim/thing_one.h"

#include "config_check.h"
#include "fido/sim/kinematics.h"
#include "fido/sim/sensors.h"
#include "wheeled.h"

namespace fido::sim {

void ThingOneConfig::validate() const {
  constexpr const char* kOwner = "ThingOneConfig";
  detail::require_positive(kOwner, "max_speed", max_speed);
  detail::require_positive(kOwner, "wheelbase", wheelbase);
  motors.validate(kOwner);
  detail::require_non_negative(kOwner, "light_noise", light_noise);
  detail::require_non_negative(kOwner, "gyro_noise", gyro_noise);
  detail::require_non_negative(kOwner, "acceleration_noise", acceleration_noise);
  detail::require_non_negative(kOwner, "microphone_noise", microphone_noise);
  detail::require_non_negative(kOwner, "motor_sound", motor_sound);
}

ThingOne::ThingOne(const ThingOneConfig& config, std::uint64_t seed)
    : config_(detail::validated(config)), noise_(seed), motors_(kMotors, config.motors, noise_) {
  world_.outputs.motors.assign(kMotors, 0.0);
  place({});
}

void ThingOne::place(const Pose& pose) {
  detail::place_at_rest(world_, motors_, pose);
  reading_ = read(&noise_);
}

void ThingOne::step(std::span<const double> commands) {
  detail::command_motors(world_, motors_, commands);  // validates first
  detail::step_wheels<kMotors>(world_, motors_, config_.max_speed,
                               [this](const std::array<double, kMotors>& v) {
                                 return differential_twist(v[0], v[1], config_.wheelbase);
                               });
  reading_ = read(&noise_);
}

ThingOneReading ThingOne::exact_reading() const { return read(nullptr); }

ThingOneReading ThingOne::read(Rng* noise) const {
  const ImuReading imu = read_imu(world_);
  ThingOneReading r{light_intensity(world_), imu.gyro, imu.acceleration.x,
                    microphone_level(world_) + config_.motor_sound * motors_.mean_effort()};
  if (noise == nullptr) return r;
  // A fixed order of draws keeps runs reproducible.
  r.light = noisy(r.light, config_.light_noise, *noise);
  r.yaw_rate = noisy(r.yaw_rate, config_.gyro_noise, *noise);
  r.forward_acceleration = noisy(r.forward_acceleration, config_.acceleration_noise, *noise);
  r.microphone = noisy(r.microphone, config_.microphone_noise, *noise);
  return r;
}

}  // namespace fido::sim
