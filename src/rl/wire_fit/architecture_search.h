// Dynamic model architecture (paper §3.5): SPSA (Spall 1992; Eq. 8, 9) over the number of hidden
// neurons per layer and the number of wires, with pruning by the sensitivity estimate of Eq. 10
// (Karnin 1990, surveyed by Reed 1993).
//
// Every `interval` rewards the search perturbs u = (neurons, wires) by ±c_n in both coordinates at
// once, builds the two models m(u ± c_n Δ) from the current one (adding neurons or pruning the
// least sensitive; adding wires or removing the lowest), trains each briefly on half of a replay
// sample, and scores J = mean squared TD error on the other half. Then
//   ĝ_i = (J+ - J-) / (2 c_n Δ_i) / J̄      (Eq. 9, J made relative by the mean of the two)
//   u ← clamp(u - a_n ĝ)                    (Eq. 8)
// and when round(u) differs from the live model, the live model is resized the same way. The cost
// is bounded: 2 · spsa_epochs · spsa_sample/2 updates and spsa_sample evaluations per step.
#pragma once

#include <cstddef>
#include <cstdint>

#include "fido/rng.h"
#include "rl/replay_memory.h"
#include "rl/wire_fit/wire_fit_q.h"

namespace fido::rl {

struct SpsaSettings {
  std::size_t min_hidden = 4, max_hidden = 32;
  std::size_t min_wires = 2, max_wires = 16;
  double gain = 4.0;          // a
  double perturbation = 2.0;  // c
  std::size_t sample = 16;
  std::size_t epochs = 2;
};

// Resizes `model` to `hidden` neurons in every hidden layer and `wires` wires. The SPSA iterate
// follows the first hidden layer's width; deeper layers are brought to the same width.
void resize_model(WireFitQ& model, std::size_t hidden, std::size_t wires, Rng& rng);

class ArchitectureSearch {
 public:
  ArchitectureSearch() = default;
  ArchitectureSearch(double hidden, double wires) : hidden_(hidden), wires_(wires) {}

  // One SPSA step. Returns true when the live model's architecture changed. Does nothing (and
  // returns false) while the memory holds fewer than settings.sample experiences.
  bool step(WireFitQ& model, const ReplayMemory& memory, Rng& rng, const SpsaSettings& settings);

  double hidden() const { return hidden_; }
  double wires() const { return wires_; }
  std::uint64_t iteration() const { return iteration_; }
  void restore(double hidden, double wires, std::uint64_t iteration) {
    hidden_ = hidden;
    wires_ = wires;
    iteration_ = iteration;
  }

 private:
  double hidden_ = 0, wires_ = 0;  // the continuous SPSA iterate u
  std::uint64_t iteration_ = 0;    // n
};

}  // namespace fido::rl
