// Encoding and decoding a whole learner (its config, then its state) in the model container, for
// the learners' *_io.cpp. How fields are described and how the format changes: archive.h.
//
// A learner whose state lives in `Impl` (with a member `config` of type Config and a constructor
// Impl(Config)) provides three functions in fido::persist:
//   template <class Ar, Persisted<Config> C> void serialize(Ar& ar, C& config);
//       every field of the config;
//   void check_loaded(Reader& ar, const Config& config);
//       run after the config is read and before Impl is built from it: validate it (validate_loaded
//       below) and bound the sizes it implies by the bytes left (check_config_fits, replay_io.h),
//       so that a corrupted count fails here instead of allocating wildly in the constructor;
//   template <class Ar, Persisted<Impl> M> void serialize_state(Ar& ar, M& m);
//       everything else a loaded learner needs to continue exactly as the saved one would have,
//       with the reader's checks that the state fits the config.
// and then
//   std::vector<std::uint8_t> L::to_bytes() const { return persist::encode_model(kind, *impl_); }
//   L L::decode(bytes, source) { return L(persist::decode_model<Impl>(bytes, kind, source)); }
// with its own ModelKind (model_format.h).
#pragma once

#include <cstdint>
#include <memory>
#include <span>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "fido/rng.h"
#include "persist/archive.h"
#include "persist/byte_io.h"
#include "persist/model_format.h"

namespace fido::persist {

// Throws ModelError "<source>: invalid config: ..." unless config.validate() accepts it.
template <class Config>
void validate_loaded(Reader& ar, const Config& config) {
  try {
    config.validate();
  } catch (const std::invalid_argument& e) {
    ar.fail({"invalid config: ", e.what()});
  }
}

// What every payload starts with, from format version 2 on: which program wrote it. Nothing
// depends on it; it tells whoever holds a model that no longer loads where it came from (and it
// is the field that proved the path of archive.h's "Adding a field"). Version-1 files load with an
// empty writer.
struct Provenance {
  std::string writer;  // "fido 0.1.0": the library and its version (writer_name())
};
inline constexpr std::size_t kMaxWriterLength = 64;

// Throws ModelError unless `writer` is at most kMaxWriterLength printable ASCII characters.
void check_writer(Reader& ar, const std::string& writer);

template <class Ar, Persisted<Provenance> P>
void serialize(Ar& ar, P& p) {
  ar.since(2, p.writer, "writer");
  if constexpr (Ar::loading) check_writer(ar, p.writer);
}

// A learner's random generator: its four words (a reader refuses the all-zero state, from which
// xoshiro256** never leaves).
template <class Ar, Persisted<Rng> R>
void serialize(Ar& ar, R& rng) {
  Rng::State state{};
  ar.staged(rng.state(), state, "random generator state");
  if constexpr (Ar::loading) {
    ar.require(state != Rng::State{}, "corrupted: the random generator's state is all zero");
    rng.set_state(state);
  }
}

// The provenance at the start of a model's payload, of any kind: for messages about a model.
// Throws ModelError as open_frame() does, and for a provenance that does not read.
Provenance read_provenance(std::span<const std::uint8_t> bytes, const std::string& source);

template <class Impl>
void write_payload(Writer& ar, const Impl& m) {
  ar(Provenance{std::string(writer_name())}, "provenance");
  ar(m.config, "config");
  serialize_state(ar, m);
}

// The learner's model: framed, checksummed bytes in today's format. A counting pass sizes the
// buffer exactly and the payload is framed in place, so the peak heap is the learner plus its
// bytes (what a microcontroller's budget must hold, docs/small-hardware.md), not a payload, its
// copy and the geometric growth of a vector.
template <class Impl>
std::vector<std::uint8_t> encode_model(ModelKind kind, const Impl& m) {
  ByteWriter counter;
  Writer counting(counter);
  write_payload(counting, m);
  std::vector<std::uint8_t> bytes;
  bytes.reserve(kFrameHeaderBytes + counter.written() + kFrameTrailerBytes);
  bytes.resize(kFrameHeaderBytes);
  ByteWriter out(bytes);
  Writer ar(out);
  write_payload(ar, m);
  frame_model_in_place(kind, bytes);
  return bytes;
}

// The learner in `bytes`, of any format version this build reads. Throws ModelError naming
// `source` for bytes that are not a sound model of this kind.
template <class Impl>
std::unique_ptr<Impl> decode_model(std::span<const std::uint8_t> bytes, ModelKind kind,
                                   const std::string& source) {
  const Frame frame = unframe_model(bytes, kind, source);
  ByteReader in(frame.payload, source);
  Reader ar(in, frame.version);
  Provenance provenance;
  ar(provenance, "provenance");
  std::remove_cvref_t<decltype(std::declval<Impl&>().config)> config;
  ar(config, "config");
  check_loaded(ar, config);
  auto m = std::make_unique<Impl>(std::move(config));
  serialize_state(ar, *m);
  in.expect_end();
  return m;
}

}  // namespace fido::persist
