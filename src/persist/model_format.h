// The model container: framing, checksum and atomic file writes.
//
// Layout (all integers little-endian):
//   offset 0   8 bytes  magic "\x89FIDO\r\n\x1a" (the PNG trick: catches text-mode mangling)
//   offset 8   u32      format version (kFormatVersion)
//   offset 12  u32      model kind (ModelKind)
//   offset 16  u64      payload size in bytes
//   offset 24  payload
//   end - 4    u32      CRC-32 (IEEE 802.3) of every byte before it
// A reader rejects a wrong magic, a newer version, another kind, a size that does not match, and a
// checksum mismatch, each with its own message, before it parses any of the payload.
#pragma once

#include <cstddef>
#include <cstdint>
#if !defined(FIDO_NO_FILESYSTEM)
#include <filesystem>
#endif
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace fido::persist {

// The version this build writes; it reads every version from 1 to this one. How to change the
// format (a new version, a default for old files, fixtures): persist/archive.h.
// Version 1: the first release. Version 2: every payload starts with the name of the program that
// wrote it (Provenance, learner_io.h). Version 3: the kernel learner's shared action weight
// (KernelQLearnerConfig::shared_action_weights and its grid index). Version 4: the kernel
// learner's searched local scale (local_variance_scales, local_variance_prior_width, its index).
// Version 5: the kernel learner's credit groups (KernelQLearner::learn_credited): each point's
// noise scale, credit weight and group, the next group, and the search snapshot's noise scales.
// Version 6: the kernel learner's action_length_hold_points (older files load with 32, the
// constant they were trained with).
inline constexpr std::uint32_t kFormatVersion = 6;
inline constexpr std::size_t kFrameHeaderBytes = 24;  // magic, version, kind, payload size
inline constexpr std::size_t kFrameTrailerBytes = 4;  // CRC-32

enum class ModelKind : std::uint32_t {
  control_system = 1,
  discrete_q_learner = 2,
  kernel_q_learner = 3,
};

// "a Fido ControlSystem", "a DiscreteQLearner", "a KernelQLearner", or "an unknown kind of model".
const char* kind_name(ModelKind kind);

// "fido <version>": this build, as the models it writes name their writer.
std::string_view writer_name();

std::uint32_t crc32(std::span<const std::uint8_t> data);

// A checked container: the version and kind from its header, and a view of its payload.
struct Frame {
  std::uint32_t version = 0;
  ModelKind kind{};
  std::span<const std::uint8_t> payload;
};

// Wraps a payload in the container.
std::vector<std::uint8_t> frame_model(ModelKind kind, std::span<const std::uint8_t> payload);
// The same framing without a copy of the payload, for small heaps: `buffer` holds
// kFrameHeaderBytes placeholder bytes followed by the payload. Fills in the header and appends the
// checksum; the result equals frame_model(kind, payload).
void frame_model_in_place(ModelKind kind, std::vector<std::uint8_t>& buffer);
// Checks the container (magic, version, size, checksum) and returns what it holds, of any kind.
// `source` names the file in errors (ModelError "<source>: <problem>").
Frame open_frame(std::span<const std::uint8_t> bytes, const std::string& source);
// open_frame(), and rejects a container of another kind than `kind`.
Frame unframe_model(std::span<const std::uint8_t> bytes, ModelKind kind, const std::string& source);

#if !defined(FIDO_NO_FILESYSTEM)  // CMake option FIDO_WITH_FILESYSTEM; model_file.cpp
// Writes to "<file>.tmp-<pid>-<n>" in the same folder, flushes it to disk and renames it over `file`,
// so a crash leaves either the old model or the new one. Throws ModelError on failure.
void write_file_atomically(const std::filesystem::path& file, std::span<const std::uint8_t> bytes);
// Reads a whole file. Throws ModelError naming the file when it cannot.
std::vector<std::uint8_t> read_file(const std::filesystem::path& file);
#endif

}  // namespace fido::persist
