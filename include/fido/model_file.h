// Model files of any learner, and writing a model's bytes to a file.
//
// learner_from_bytes() and load_learner() open a model of any of the three learners (the
// container records which learner wrote it) as a fido::Learner, for programs such as `fido serve
// --model` that take whatever model they are given. write_model_file() is for programs that
// serialise on one thread and write on another: `bytes = learner.to_bytes()` is quick, and the
// (slower, fsync'ed) write can then run off the learner's thread; ControlSystem::save(file) is the
// same as write_model_file(file, to_bytes()).
#pragma once

#include <cstdint>
#if !defined(FIDO_NO_FILESYSTEM)
#include <filesystem>
#endif
#include <memory>
#include <span>
#include <string>

#include "fido/learner.h"

namespace fido {

// The learner in `bytes`: a ControlSystem, DiscreteQLearner or KernelQLearner. Throws ModelError
// ("<source>: <problem>") for bytes that are not a sound model of one of them.
std::unique_ptr<Learner> learner_from_bytes(std::span<const std::uint8_t> bytes,
                                            const std::string& source = "<memory>");

#if !defined(FIDO_NO_FILESYSTEM)  // CMake option FIDO_WITH_FILESYSTEM; not in builds without one
// The learner in `file`, of whichever kind wrote it. Throws ModelError naming the file.
std::unique_ptr<Learner> load_learner(const std::filesystem::path& file);

// Writes `bytes` to a temporary file beside `file`, flushes it to disk and renames it over `file`,
// so that a crash leaves either the old file or the new one, never a torn one. Throws ModelError
// naming the file on failure.
void write_model_file(const std::filesystem::path& file, std::span<const std::uint8_t> bytes);
#endif  // !FIDO_NO_FILESYSTEM

}  // namespace fido
