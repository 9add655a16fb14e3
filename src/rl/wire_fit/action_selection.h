// Boltzmann action selection over continuous actions (paper §3.3, Eq. 7).
//
// The paper's code enumerated a grid of levels^dims actions, which is exponential in the number
// of action dimensions. Here the candidates are the wires' own actions (one of them is the greedy
// action), a few uniform draws from the box and a few Gaussian perturbations of the best wire: a
// fixed number, each valued by Eq. 4 in O(wires · dims). The cost is linear in dims.
#pragma once

#include <cstddef>

#include "fido/rl/wire_fitting.h"
#include "fido/rng.h"

namespace fido::rl {

struct CandidateConfig {
  std::size_t random = 8;   // uniform draws from [-1, 1]^dims
  std::size_t local = 4;    // perturbations of the best wire
  Scalar local_spread = Scalar(0.15);
};

// The best wire's action, clamped to [-1, 1]: the greedy action.
void greedy_action(const Eigen::Ref<const Matrix>& wires, Vector& action);

class BoltzmannSelector {
 public:
  // Draws an action (normalised) with p(a) ∝ exp(Q(a) / T) over the candidates (Eq. 7).
  // Reuses its buffers: no allocation once warmed up.
  const Vector& select(const Eigen::Ref<const Matrix>& wires, const WireFitter& fitter,
                       Scalar temperature, const CandidateConfig& config, Rng& rng);

 private:
  Matrix candidates_;
  Vector values_;
  Vector chosen_;
};

}  // namespace fido::rl
