// Encoding of a replay memory inside a model payload, shared by both learners.
#pragma once

#include <cstddef>
#include <span>

#include "persist/byte_io.h"
#include "rl/replay_memory.h"

namespace fido::persist {

void write_replay(ByteWriter& w, const rl::ReplayMemory& memory);
// Reads into `memory`; fails (ModelError) unless the stored memory has exactly `capacity` columns
// of `state_dims`-sized states and `action_dims`-sized actions.
void read_replay(ByteReader& r, rl::ReplayMemory& memory, std::size_t state_dims,
                 std::size_t action_dims, std::size_t capacity);

// Fails unless the doubles that a config implies (a network with these layer sizes plus
// `other_doubles`) fit in what remains of the file. Run it before building anything from a config
// just read, so a corrupted size cannot make the constructor allocate wildly.
void check_config_fits(ByteReader& r, std::size_t inputs, std::span<const std::size_t> hidden,
                       std::size_t outputs, double other_doubles);

}  // namespace fido::persist
