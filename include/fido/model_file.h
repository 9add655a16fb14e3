// Writing a model's bytes to a file, for programs that serialise on one thread and write on
// another: `bytes = learner.to_bytes()` is quick, and the (slower, fsync'ed) write can then run off
// the learner's thread. ControlSystem::save(file) is the same as write_model_file(file, to_bytes()).
// Not in builds without a file system (FIDO_WITH_FILESYSTEM=OFF, which defines FIDO_NO_FILESYSTEM).
#pragma once

#if !defined(FIDO_NO_FILESYSTEM)

#include <cstdint>
#include <filesystem>
#include <span>

namespace fido {

// Writes `bytes` to a temporary file beside `file`, flushes it to disk and renames it over `file`,
// so that a crash leaves either the old file or the new one, never a torn one. Throws ModelError
// naming the file on failure.
void write_model_file(const std::filesystem::path& file, std::span<const std::uint8_t> bytes);

}  // namespace fido

#endif  // !FIDO_NO_FILESYSTEM
