#include "fido/sim/trial_window.h"

#include <cmath>

namespace fido::sim {

bool TrialWindow::record(double s_after, double progress_step) {
  in_band_steps = std::abs(s_after) <= band ? in_band_steps + 1 : 0;
  progress[next] = progress_step;
  next = (next + 1) % kSteps;
  if (in_band_steps < kSteps) return false;
  double total = 0.0;
  for (double p : progress) total += p;
  return total / static_cast<double>(kSteps) >= min_progress;
}

}  // namespace fido::sim
