// The motors of the paper's three hardware robots (docs/hardware-tasks.md), with the
// imperfections real motors have: each motor's gain differs from the nominal one, small commands
// do nothing (a dead band), and a new command takes effect only after a lag. A command is a
// fraction of full speed in [-1, 1]; what a motor actually delivers is its "drive", in the same
// units.
//
// A control step (one action) is divided into ticks_per_step physics ticks; the first lag_ticks
// ticks of a step still run the previous step's command. The gains are drawn once, from the
// robot's seed, so each run has its own robot, as each physical robot is its own.
#pragma once

#include <array>
#include <cstddef>
#include <span>

#include "fido/rng.h"

namespace fido::sim {

struct MotorImperfections {
  // Each motor's gain is drawn uniformly from [1 - gain_spread, 1 + gain_spread]; in [0, 1).
  double gain_spread = 0.10;
  // |command| < dead_band drives nothing; command units (fractions of full speed), in [0, 1).
  double dead_band = 0.08;
  std::size_t ticks_per_step = 4;  // physics ticks per control step, >= 1
  // Ticks at the start of each step that still run the previous step's command, in
  // [0, ticks_per_step]: 1 of 4 is a quarter of a step of actuation lag; ticks_per_step is a
  // whole step.
  std::size_t lag_ticks = 1;

  // Throws std::invalid_argument naming the field (prefixed by `owner`) and the bad value.
  void validate(const char* owner) const;
  // The ideal motor: gain 1, no dead band, no lag, one tick per step.
  static MotorImperfections none();
};

class Motors {
 public:
  static constexpr std::size_t kMaxMotors = 5;

  // `count` motors (1 to kMaxMotors) at rest, gains drawn from `rng`. Throws
  // std::invalid_argument for a bad count or config.
  Motors(std::size_t count, const MotorImperfections& config, Rng& rng);

  std::size_t count() const { return count_; }
  const MotorImperfections& config() const { return config_; }
  double gain(std::size_t motor) const { return gains_.at(motor); }
  // Sets every gain by hand (tests, a calibrated robot). Throws std::invalid_argument for a wrong
  // count or a non-finite or negative gain.
  void set_gains(std::span<const double> gains);

  // "Unplugs" a motor: from now on its command is ignored and it drives nothing. Throws
  // std::out_of_range for a bad index.
  void unplug(std::size_t motor);
  bool plugged(std::size_t motor) const { return !unplugged_.at(motor); }

  // Takes one step's commands (each clamped to [-1, 1]). Throws std::invalid_argument for a wrong
  // count or a non-finite value, leaving the motors unchanged.
  void command(std::span<const double> commands);
  // What `motor` delivers during tick `tick` (0-based) of the step last commanded: gain · command
  // outside the dead band, else 0; the previous step's command for the first lag_ticks ticks.
  double drive(std::size_t motor, std::size_t tick) const;
  // The mean of |drive| over this step's ticks and the motors (for the microphone), in [0, ~1.1].
  double mean_effort() const;
  // Stops at once: the previous and the current command become 0 (the robot is picked up).
  void stop();

  // One command through gain and dead band, as drive() applies it.
  static double effective(double command, double gain, double dead_band);

 private:
  MotorImperfections config_;
  std::size_t count_;
  std::array<double, kMaxMotors> gains_{};
  std::array<double, kMaxMotors> previous_{};  // effective drive of the last step
  std::array<double, kMaxMotors> current_{};   // effective drive of this step
  std::array<bool, kMaxMotors> unplugged_{};
};

// Gaussian sensor noise: value + sigma · N(0, 1), drawn from `rng` (nothing drawn when sigma = 0).
double noisy(double value, double sigma, Rng& rng);

}  // namespace fido::sim
