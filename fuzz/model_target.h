// The body of the model fuzz targets: a learner's from_bytes() on any bytes.
//
// Properties, for every input:
//   - from_bytes() returns a learner or throws fido::ModelError whose message starts with
//     "<memory>: "; nothing else (no crash, no other exception, no hang, no sanitizer report);
//   - a learner that loads is usable: best_action() and choose_action() give valid actions (inside
//     the box, or one of the discrete actions). (reward() is left to tests/api/persistence_test,
//     which uses learners loaded from every edit of a trained model's config in a child process:
//     here one reward, with its replays and architecture steps, took two thirds of the time.)
//   - what it saves loads again and saves the same bytes, and (in a double build) a model of
//     today's format version saves exactly the bytes it was read from, but for the writer's name:
//     nothing is dropped or normalised on the way.
// A random change almost never passes the CRC-32, so each input is also tried with its payload
// size and checksum made right: the fuzzer's mutations then reach the payload's reader.
#pragma once

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <string_view>
#include <type_traits>
#include <vector>

#include "fido/control_system.h"
#include "fido/discrete_q_learner.h"
#include "fido/errors.h"
#include "fido/kernel_q_learner.h"
#include "fido/scalar.h"
#include "fuzz_target.h"
#include "persist/model_format.h"

namespace fido::fuzz {

inline bool valid_action(const ControlSystem& l, const std::vector<double>& a) {
  const ControlSystemConfig& c = l.config();
  if (a.size() != c.action_dims()) return false;
  for (std::size_t d = 0; d < a.size(); ++d) {
    if (!(a[d] >= c.action_min[d] && a[d] <= c.action_max[d])) return false;
  }
  return true;
}

inline bool valid_action(const DiscreteQLearner& l, const std::vector<double>& a) {
  const auto& actions = l.config().actions;
  return std::find(actions.begin(), actions.end(), a) != actions.end();
}

inline bool valid_action(const KernelQLearner& l, const std::vector<double>& a) {
  const KernelQLearnerConfig& c = l.config();
  if (a.size() != c.action_dims()) return false;
  for (std::size_t d = 0; d < a.size(); ++d) {
    if (!(a[d] >= c.action_min[d] && a[d] <= c.action_max[d])) return false;
  }
  return true;
}

// `bytes` with the header's payload size and the trailing CRC-32 set to match (model_format.h).
inline std::vector<std::uint8_t> resealed(std::span<const std::uint8_t> bytes) {
  std::vector<std::uint8_t> b(bytes.begin(), bytes.end());
  const std::uint64_t payload = b.size() - persist::kFrameHeaderBytes - persist::kFrameTrailerBytes;
  for (int i = 0; i < 8; ++i) b[16 + i] = static_cast<std::uint8_t>(payload >> (8 * i));
  const std::uint32_t crc = persist::crc32(std::span(b.data(), b.size() - 4));
  for (int i = 0; i < 4; ++i) b[b.size() - 4 + i] = static_cast<std::uint8_t>(crc >> (8 * i));
  return b;
}

// The payload of a sound model of today's version after its provenance (the writer's name, which
// names whoever saves: learner_io.h).
inline std::span<const std::uint8_t> state_bytes(std::span<const std::uint8_t> model) {
  const auto payload = persist::open_frame(model, "<memory>").payload;
  std::uint64_t writer = 0;
  for (int i = 0; i < 8; ++i) writer |= static_cast<std::uint64_t>(payload[i]) << (8 * i);
  return payload.subspan(8 + static_cast<std::size_t>(writer));
}

inline std::uint32_t header_version(std::span<const std::uint8_t> bytes) {
  std::uint32_t v = 0;
  for (int i = 0; i < 4; ++i) v |= static_cast<std::uint32_t>(bytes[8 + i]) << (8 * i);
  return v;
}

template <class L>
void load_and_use(std::span<const std::uint8_t> bytes) {
  std::optional<L> l;
  try {
    l.emplace(L::from_bytes(bytes));
  } catch (const ModelError& e) {
    FIDO_FUZZ_CHECK(std::string_view(e.what()).starts_with("<memory>: "));
    return;
  }
  const std::vector<std::uint8_t> saved = l->to_bytes();
  // (A float build rounds the values it reads, so it writes other bytes than it read.)
  if (header_version(bytes) == persist::kFormatVersion && std::is_same_v<Scalar, double>) {
    const auto before = state_bytes(bytes), after = state_bytes(saved);
    FIDO_FUZZ_CHECK(std::equal(before.begin(), before.end(), after.begin(), after.end()));
  } else {  // today's bytes of the same learner must load back to themselves
    FIDO_FUZZ_CHECK(L::from_bytes(saved).to_bytes() == saved);
  }

  const std::vector<double> state(l->config().state_dims, 0.25), far(l->config().state_dims, -30.0);
  FIDO_FUZZ_CHECK(valid_action(*l, l->best_action(state)));
  FIDO_FUZZ_CHECK(valid_action(*l, l->best_action(far)));
  FIDO_FUZZ_CHECK(valid_action(*l, l->choose_action(state)));
}

template <class L>
int fuzz_model(const std::uint8_t* data, std::size_t size) {
  const std::span<const std::uint8_t> bytes(data, size);
  if (size < persist::kFrameHeaderBytes + persist::kFrameTrailerBytes) {
    load_and_use<L>(bytes);
    return 0;
  }
  const std::vector<std::uint8_t> sealed = resealed(bytes);
  if (!std::equal(sealed.begin(), sealed.end(), bytes.begin(), bytes.end())) load_and_use<L>(bytes);
  load_and_use<L>(sealed);
  return 0;
}

}  // namespace fido::fuzz
