// The line-following tasks' trial end (docs/benchmark.md's line and noisy-line, and Thing Two's
// line-following): the robot within `band` of the line after each of the last kSteps steps, with
// a mean progress along the line of at least `min_progress` per step over them.
#pragma once

#include <array>
#include <cstddef>

namespace fido::sim {

struct TrialWindow {
  static constexpr std::size_t kSteps = 10;
  double band = 60.0;          // px: |s| <= band counts as on the line
  double min_progress = 10.0;  // px/step: the mean progress that counts as moving forward
  std::size_t in_band_steps = 0;   // consecutive steps ending with |s| <= band
  std::array<double, kSteps> progress{};
  std::size_t next = 0;  // ring index into progress

  // Records one step (s_after: the signed distance after it; progress_step: its displacement
  // along the line); returns true when the trial ends with it.
  bool record(double s_after, double progress_step);
};

}  // namespace fido::sim
