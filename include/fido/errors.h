// The library's error types.
//
// Three channels, as everywhere in Fido:
// - a broken internal invariant is a bug and trips FIDO_ASSERT;
// - a bad argument from the caller (wrong dimension, NaN, empty box) throws std::invalid_argument
//   and leaves the object unchanged;
// - bad data from outside (a model file or buffer) throws fido::ModelError, whose message names the
//   source and the problem.
#pragma once

#include <stdexcept>

namespace fido {

// A model file or buffer could not be read: truncated, corrupted, of another kind, or written by a
// newer version of the format. The message starts with the file name (or "<memory>").
class ModelError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace fido
