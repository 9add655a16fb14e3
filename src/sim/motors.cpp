#include "fido/sim/motors.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "config_check.h"

namespace fido::sim {

void MotorImperfections::validate(const char* owner) const {
  using detail::require_field;
  require_field(gain_spread >= 0.0 && gain_spread < 1.0, owner, "motors.gain_spread", gain_spread,
                "in [0, 1)");
  require_field(dead_band >= 0.0 && dead_band < 1.0, owner, "motors.dead_band", dead_band,
                "in [0, 1)");
  require_field(ticks_per_step >= 1 && ticks_per_step <= 1000, owner, "motors.ticks_per_step",
                static_cast<double>(ticks_per_step), "in [1, 1000]");
  require_field(lag_ticks <= ticks_per_step, owner, "motors.lag_ticks",
                static_cast<double>(lag_ticks), "at most motors.ticks_per_step");
}

MotorImperfections MotorImperfections::none() {
  MotorImperfections m;
  m.gain_spread = 0.0;
  m.dead_band = 0.0;
  m.ticks_per_step = 1;
  m.lag_ticks = 0;
  return m;
}

Motors::Motors(std::size_t count, const MotorImperfections& config, Rng& rng)
    : config_(config), count_(count) {
  if (count < 1 || count > kMaxMotors) {
    throw std::invalid_argument("Motors: count must be in [1, " + std::to_string(kMaxMotors) +
                                "], got " + std::to_string(count));
  }
  config.validate("Motors");
  for (std::size_t i = 0; i < count_; ++i) {
    gains_[i] = rng.uniform(1.0 - config.gain_spread, 1.0 + config.gain_spread);
  }
}

void Motors::set_gains(std::span<const double> gains) {
  if (gains.size() != count_) {
    throw std::invalid_argument("Motors::set_gains: expected " + std::to_string(count_) +
                                " gains, got " + std::to_string(gains.size()));
  }
  for (double g : gains) {
    if (!std::isfinite(g) || g < 0.0) {
      throw std::invalid_argument("Motors::set_gains: a gain must be finite and >= 0");
    }
  }
  std::copy(gains.begin(), gains.end(), gains_.begin());
}

void Motors::unplug(std::size_t motor) {
  if (motor >= count_) throw std::out_of_range("Motors::unplug: no motor " + std::to_string(motor));
  unplugged_[motor] = true;
}

double Motors::effective(double command, double gain, double dead_band) {
  const double c = std::clamp(command, -1.0, 1.0);
  return std::abs(c) < dead_band ? 0.0 : gain * c;
}

void Motors::command(std::span<const double> commands) {
  if (commands.size() != count_) {
    throw std::invalid_argument("Motors::command: expected " + std::to_string(count_) +
                                " commands, got " + std::to_string(commands.size()));
  }
  for (double c : commands) {
    if (!std::isfinite(c)) throw std::invalid_argument("Motors::command: non-finite command");
  }
  previous_ = current_;
  for (std::size_t i = 0; i < count_; ++i) {
    current_[i] = unplugged_[i] ? 0.0 : effective(commands[i], gains_[i], config_.dead_band);
  }
}

double Motors::drive(std::size_t motor, std::size_t tick) const {
  return tick < config_.lag_ticks ? previous_.at(motor) : current_.at(motor);
}

double Motors::mean_effort() const {
  const auto ticks = static_cast<double>(config_.ticks_per_step);
  const auto lag = static_cast<double>(config_.lag_ticks);
  double total = 0.0;
  for (std::size_t i = 0; i < count_; ++i) {
    total += lag * std::abs(previous_[i]) + (ticks - lag) * std::abs(current_[i]);
  }
  return total / (ticks * static_cast<double>(count_));
}

void Motors::stop() {
  previous_ = {};
  current_ = {};
}

double noisy(double value, double sigma, Rng& rng) {
  return sigma == 0.0 ? value : value + sigma * rng.normal();
}

}  // namespace fido::sim
