// How a replay memory is persisted inside a model payload (archive.h), for every learner that
// keeps one; and a bound on a just-read config, for loaders.
#pragma once

#include <cstddef>
#include <span>

#include "persist/archive.h"
#include "rl/replay_memory.h"

namespace fido::persist {

// The shape that a learner's config gives its replay memory.
struct ReplayShape {
  std::size_t state_dims = 0, action_dims = 0, capacity = 0;
};

// Fails (ModelError) unless the staged columns have `shape`; then restores `memory` from them.
void restore_replay(Reader& ar, rl::ReplayMemory& memory, const ReplayShape& shape, Matrix states,
                    Matrix actions, Vector rewards, Matrix next_states, std::size_t size,
                    std::size_t head);

// Size and head, then the columns: states, actions, rewards, next states.
template <class Ar, Persisted<rl::ReplayMemory> M>
void serialize_replay(Ar& ar, M& memory, const ReplayShape& shape) {
  std::size_t size = memory.size(), head = memory.head();
  Matrix states, actions, next_states;
  Vector rewards;
  ar(size, "replay size");
  ar(head, "replay head");
  ar.staged(memory.states(), states, "replay states");
  ar.staged(memory.actions(), actions, "replay actions");
  ar.staged(memory.rewards(), rewards, "replay rewards");
  ar.staged(memory.next_states(), next_states, "replay next states");
  if constexpr (Ar::loading) {
    restore_replay(ar, memory, shape, std::move(states), std::move(actions), std::move(rewards),
                   std::move(next_states), size, head);
  }
}

// Fails unless the doubles that a config implies (a network with these layer sizes plus
// `other_doubles`) fit in what remains of the file. Run it before building anything from a config
// just read, so a corrupted size cannot make the constructor allocate wildly.
void check_config_fits(Reader& ar, std::size_t inputs, std::span<const std::size_t> hidden,
                       std::size_t outputs, double other_doubles);

}  // namespace fido::persist
