// fido::memory_bound(KernelQLearnerConfig) (kernel_q_learner.h): the heap a KernelQLearner holds
// at its peak, counted block by block from src/rl/kernel's data structures, all of which are
// allocated at full capacity when the learner is built. The peak is during to_bytes() of a full
// memory: the learner, the model's bytes and the copies its writer stages.
#include <algorithm>
#include <cstddef>
#include <cstdint>

#include "fido/kernel_q_learner.h"
#include "rl/heap_tally.h"
#include "rl/kernel/action_search.h"
#include "rl/kernel/hyperparameter_search.h"
#include "rl/kernel/kernel_q_learner_impl.h"

namespace fido {

std::size_t memory_bound(const KernelQLearnerConfig& c) {
  c.validate();
  const std::size_t cap = c.memory_capacity, d = c.state_dims, m = c.action_dims(), dx = d + m;
  const std::size_t w = c.change_window;
  const std::size_t levels = rl::kernel::grid_levels(c.search_points, m);
  std::size_t grid = 1;
  for (std::size_t i = 0; i < m; ++i) grid *= levels;
  const std::size_t grids = c.state_length_scales.size() + c.action_length_scales.size() +
                            c.linear_weights.size() + c.noise_variances.size() + c.state_degrees.size() +
                            c.shared_action_weights.size() + c.local_variance_scales.size();

  HeapTally t;
  t.block(sizeof(KernelQLearner::Impl));
  // The config, and the search's copy of the grids.
  const auto config_blocks = [&] {
    t.doubles(m);
    t.doubles(m);
    t.doubles(c.state_length_scales.size());
    t.doubles(c.action_length_scales.size());
    t.doubles(c.linear_weights.size());
    t.doubles(c.noise_variances.size());
    t.block(c.state_degrees.size() * sizeof(std::size_t));
    t.doubles(c.shared_action_weights.size());
    t.doubles(c.local_variance_scales.size());
  };
  config_blocks();
  t.doubles(c.state_length_scales.size());
  t.doubles(c.action_length_scales.size());
  t.doubles(c.linear_weights.size());
  t.doubles(c.noise_variances.size());
  t.block(c.state_degrees.size() * sizeof(std::size_t));
  t.doubles(c.shared_action_weights.size());
  t.doubles(c.local_variance_scales.size());
  // TransitionModel: inputs, rewards, next states, targets, alpha, noise scales, credit weights,
  // groups, factor and its scratch, k(x), the Gram matrix for refactoring, the E-step's scratch
  // (a group's m^2 + 2m: m <= kKernelMaxCreditGroup, and a group in memory has at most `cap`).
  const std::size_t g = kKernelMaxCreditGroup, in_memory = std::min(g, cap);
  t.doubles(dx * cap);
  t.doubles(cap);
  t.doubles(d * cap);
  t.doubles(cap);
  t.doubles(cap);
  t.doubles(cap);
  t.doubles(cap);
  t.block(cap * sizeof(std::uint64_t));
  t.doubles(in_memory * in_memory + 2 * in_memory);
  t.doubles(cap * cap);
  t.doubles(cap);
  t.doubles(cap);
  t.doubles(cap * cap);
  // HyperparameterSearch: Gram matrix, scratch, the sweep (candidates, scores, snapshot).
  t.doubles(cap * cap);
  t.doubles(cap);
  t.block(rl::kernel::kMaxCandidates * sizeof(rl::kernel::GridIndex));
  t.doubles(rl::kernel::kMaxCandidates);
  t.doubles(dx * cap);
  t.doubles(cap);
  t.doubles(cap);
  // ActionSearch: six per-point vectors, the slope, the table, the grid's means, five actions.
  for (int i = 0; i < 6; ++i) t.doubles(cap);
  t.doubles(m);
  t.doubles(cap * m * levels);
  t.doubles(grid);
  for (int i = 0; i < 5; ++i) t.doubles(m);
  // Impl's vectors: pending and prepared state and action, scratch, the change window.
  for (int i = 0; i < 4; ++i) t.doubles(d);
  for (int i = 0; i < 4; ++i) t.doubles(m);
  t.doubles(dx);
  t.doubles(g * dx);  // learn_credited()'s checked members
  t.doubles(g * d);
  t.doubles(w * w);
  t.doubles(w);
  t.doubles(w);
  // to_bytes() of a full memory: the bytes, and the writer's staged copies of the memory and the
  // snapshot (each field a block; a generous 1 KiB for the fixed-size fields and the provenance).
  // And the vectors choose_action() and best_action() return or use.
  for (int i = 0; i < 3; ++i) t.doubles(std::max(d, m));
  const std::size_t memory_doubles = dx * cap + cap + d * cap + cap + cap * (cap + 1) / 2 + cap + 3 * cap;
  const std::size_t snapshot_doubles = dx * cap + 2 * cap;
  t.doubles(128 + (memory_doubles + snapshot_doubles + 4 * (d + m) + grids + 2 * rl::kernel::kMaxCandidates) +
          rl::kernel::kAxes * rl::kernel::kMaxCandidates);
  t.doubles(dx * cap);
  t.doubles(cap);
  t.doubles(d * cap);
  t.doubles(cap);
  t.doubles(cap * (cap + 1) / 2);
  t.doubles(cap);
  t.doubles(cap);  // noise scales, credit weights, groups
  t.doubles(cap);
  t.block(cap * sizeof(std::uint64_t));
  t.block(rl::kernel::kMaxCandidates * sizeof(rl::kernel::GridIndex));
  t.doubles(rl::kernel::kMaxCandidates);
  t.doubles(dx * cap);
  t.doubles(cap);
  t.doubles(cap);
  return t.total();
}

}  // namespace fido
