// fido::memory_bound (control_system.h): the heap a ControlSystem can hold at its peak, counted
// block by block from the data structures of src/rl and src/nn at their largest shapes.
#include "fido/control_system.h"

#include <algorithm>
#include <cstddef>
#include <vector>

#include "rl/wire_fit/control_system_impl.h"
#include "rl/heap_tally.h"

namespace fido {
namespace {

// The largest shape the model can take: the architecture search keeps hidden widths and wires
// within [min, max] once it moves them; they start at the config's initial sizes.
struct LargestShape {
  std::size_t state_dims, action_dims, wires;
  std::vector<std::size_t> hidden;
  std::size_t outputs() const { return wires * (action_dims + 1); }
  // Layer widths from the input to the output.
  std::vector<std::size_t> widths() const {
    std::vector<std::size_t> w{state_dims};
    w.insert(w.end(), hidden.begin(), hidden.end());
    w.push_back(outputs());
    return w;
  }
};

// The architecture can change when reward() takes architecture steps, and also when the program
// calls adapt_architecture() itself, which works whenever the replay memory holds experiences.
bool architecture_may_change(const ControlSystemConfig& c) {
  return c.architecture_search || c.experience_replay;
}

LargestShape largest_shape(const ControlSystemConfig& c) {
  LargestShape s{c.state_dims, c.action_dims(), c.initial_wires(), c.hidden_layers};
  if (architecture_may_change(c)) {
    s.wires = std::max(s.wires, c.max_wires);
    for (std::size_t& h : s.hidden) h = std::max(h, c.max_hidden);
  }
  return s;
}

// nn::Parameters: the two std::vector buffers and one weight matrix and bias vector per layer.
void parameters(HeapTally& t, const LargestShape& s) {
  const std::vector<std::size_t> w = s.widths();
  const std::size_t layers = w.size() - 1;
  t.block(layers * sizeof(Matrix));
  t.block(layers * sizeof(Vector));
  for (std::size_t l = 0; l < layers; ++l) {
    t.scalars(w[l] * w[l + 1]);
    t.scalars(w[l + 1]);
  }
}

// nn::Network::Workspace: an activation per layer (input included) and a delta per layer.
void workspace(HeapTally& t, const LargestShape& s) {
  const std::vector<std::size_t> w = s.widths();
  t.block(w.size() * sizeof(Vector));
  t.block((w.size() - 1) * sizeof(Vector));
  for (std::size_t l = 0; l < w.size(); ++l) t.scalars(w[l]);
  for (std::size_t l = 1; l < w.size(); ++l) t.scalars(w[l]);
}

// rl::WireFitQ: the network and seven more parameter-shaped arrays (trainer moments and scratch,
// Eq. 10 statistics, gradient, applied step), two workspaces and the wire matrices.
void wire_fit_q(HeapTally& t, const LargestShape& s) {
  constexpr int kParameterShaped = 8;
  for (int i = 0; i < kParameterShaped; ++i) parameters(t, s);
  workspace(t, s);
  workspace(t, s);
  for (int i = 0; i < 3; ++i) t.scalars(s.outputs());  // old, new wires and their gradient
  t.scalars(s.outputs());                               // output gradient
}

// Capacity std::vector reaches when filled by push_back to `n` elements (doubling growth).
std::size_t grown_capacity(std::size_t n) {
  std::size_t c = 1;
  while (c < n) c *= 2;
  return n == 0 ? 0 : c;
}

}  // namespace

std::size_t memory_bound(const ControlSystemConfig& config) {
  config.validate();
  const LargestShape s = largest_shape(config);
  const std::size_t S = s.state_dims, A = s.action_dims;
  HeapTally t;

  // ControlSystem::Impl itself and the config's vectors.
  t.block(sizeof(ControlSystem::Impl));
  t.block(A * sizeof(double));
  t.block(A * sizeof(double));
  t.block(config.hidden_layers.size() * sizeof(std::size_t));
  // The live model, replay memory (Sec. 3.4) and state/action buffers.
  wire_fit_q(t, s);
  const std::size_t C = config.experience_replay || config.architecture_search
                            ? config.replay_capacity
                            : 0;
  t.scalars(S * C);
  t.scalars(A * C);
  t.scalars(S * C);
  t.scalars(C);
  // pending state and action, state and next-state buffers, learn()'s experience copies, query
  for (std::size_t n : {S, A, S, S, S, A, S, A}) t.scalars(n);
  workspace(t, s);                                        // query workspace
  t.block(grown_capacity(A) * sizeof(double));            // action_centre
  t.block(grown_capacity(A) * sizeof(double));            // action_half_width
  // Boltzmann candidates (Eq. 7): the wires, the random and the local draws.
  const std::size_t candidates = s.wires + config.random_candidates + config.local_candidates;
  t.scalars(A * candidates);
  t.scalars(candidates);
  t.scalars(A);
  // What one call holds for its caller: the returned action.
  t.block(A * sizeof(double));

  // The architecture step's peak (Sec. 3.5): a candidate model, its scoring workspace, the
  // shuffled ages and the two halves, and one more parameter-shaped array for the moment a shape
  // edit holds a resized copy next to the old one.
  // (ArchitectureSearch::step does nothing while the memory cannot hold a sample.)
  if (architecture_may_change(config) && C >= config.spsa_sample && config.spsa_sample >= 2) {
    wire_fit_q(t, s);
    workspace(t, s);
    t.block(C * sizeof(std::size_t));
    t.block(config.spsa_sample / 2 * sizeof(std::size_t));
    t.block((config.spsa_sample - config.spsa_sample / 2) * sizeof(std::size_t));
    parameters(t, s);
  }
  return t.total();
}

}  // namespace fido
