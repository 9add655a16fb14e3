// Archives: each persisted type is described once, by one function that both writes and reads it
// (as cereal's and mlpack's serialize(Archive&, version) do).
//
//   template <class Ar, Persisted<Foo> F>      // F is Foo when reading, const Foo when writing
//   void serialize(Ar& ar, F& foo) {
//     ar(foo.count, "count");                  // one line per field, in the order of the file
//     ar(foo.weights, "weights");
//     ar.require(foo.count <= 100, "count out of range");  // checked when reading only
//   }
//
// Ar is Writer (to_bytes) or Reader (from_bytes/load). Writing passes `const Foo&`, so the compiler
// refuses a serialize function that changes what it writes; code that only a reader runs (taking a
// value back through a setter, checks that need more than require()) sits in
// `if constexpr (Ar::loading)`. ar.version() is the format version of the bytes: the file's when
// reading, kFormatVersion when writing. Every reader below the top gets it through `ar`.
//
// Field types (the wire format, little-endian, fixed forever; persist/byte_io.h):
//   bool, std::uint8_t and enums of one byte: 1 byte (a bool must read 0 or 1);
//   every other unsigned integer (std::size_t included): 8 bytes, so that 32- and 64-bit builds
//     read each other's files; a reader rejects a value its type cannot hold;
//   double: 8 bytes, IEEE 754 binary64 (no check: require_finite() where it matters);
//   Vector, Matrix: sizes as 8 bytes, then the entries as doubles, column-major; non-finite
//     entries are rejected;
//   std::string: its length as 8 bytes, then its bytes;
//   std::vector<T>: its length as 8 bytes, then each element; std::array<T, N>: N elements;
//   any other type: its own serialize(ar, value), found by argument-dependent lookup (declare it
//     in fido::persist, or in the type's namespace).
// Signed integers and float have no codec: a field of either type does not compile.
// A reader bounds every length by the bytes that remain, so a corrupted count cannot allocate
// wildly; every failure throws ModelError "<source>: <problem>".
//
// --- Changing the format ------------------------------------------------------------------------
// The bytes of every released version must stay readable: tests/data/models/ holds fixtures of
// each version and tests/persist/model_fixtures_test.cpp loads them all.
//
// Adding a field (what format version 2 did with Provenance::writer, learner_io.h):
//   1. Raise kFormatVersion (model_format.h) to N. Then add the field where it belongs:
//        ar.since(N, c.new_field, "new_field");
//      Writing always writes it; reading reads it from files of version >= N and otherwise leaves
//      the value the object held before reading, which is the default old files load with: a
//      config field's member initializer (decode_model reads into a default config), or what
//      Impl(config) set for a state field. A default that depends on other fields goes in
//      `if constexpr (Ar::loading) if (ar.version() < N) ...`.
//   2. Add the field's validation where the rest of its owner's is (for a config: validate()).
//   3. Run build/tests/persist/make_model_fixtures tests/data/models once, which adds the
//      fixtures of version N beside the old ones (never regenerate an old version's files: they
//      must come from the code that wrote that version), and commit them.
// Removing a field (its value is no longer used):
//   1. Raise kFormatVersion to N, and replace the field's line by
//        ar.removed(N, Type{}, "old_field");       // Type{}: a value of the field's type
//      which reads and drops the value from files older than N and writes nothing.
//   2. Where an old value must become something else (a field renamed, or changed units), read it
//      into a local under `if constexpr (Ar::loading) if (ar.version() < N)` and convert it.
//   3. Make the version-N fixtures, as above.
// Neither ever edits or reorders the lines of an older version: a line's position is its place in
// the files of every version that has it.
#pragma once

#include <array>
#include <cmath>
#include <concepts>
#include <cstdint>
#include <limits>
#include <span>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

#include "fido/scalar.h"
#include "persist/byte_io.h"
#include "persist/model_format.h"

namespace fido::persist {

// `Self` is T (reading) or const T (writing): the parameter type of every serialize function.
template <class Self, class T>
concept Persisted = std::same_as<std::remove_const_t<Self>, T>;

namespace detail {
template <class T>
struct IsStdVector : std::false_type {};
template <class T, class A>
struct IsStdVector<std::vector<T, A>> : std::true_type {};
template <class T>
struct IsStdArray : std::false_type {};
template <class T, std::size_t N>
struct IsStdArray<std::array<T, N>> : std::true_type {};

// One byte on the wire.
template <class T>
inline constexpr bool kIsByte =
    std::is_same_v<T, bool> || std::is_same_v<T, std::uint8_t> || (std::is_enum_v<T> && sizeof(T) == 1);

// The fewest bytes one item of T takes on the wire: bounds a count by what remains.
template <class T>
constexpr std::size_t min_wire_bytes() {
  if constexpr (kIsByte<T>) return 1;
  else if constexpr (std::is_same_v<T, Matrix>) return 16;
  else if constexpr (IsStdArray<T>::value) return std::tuple_size_v<T> * min_wire_bytes<typename T::value_type>();
  else if constexpr (std::is_arithmetic_v<T> || std::is_enum_v<T> || std::is_same_v<T, Vector> ||
                     std::is_same_v<T, std::string> || IsStdVector<T>::value) return 8;
  else return 1;  // a composite type: at least one byte, or a count of them could be unbounded
}

template <class T>
inline constexpr bool kNoCodec = (std::is_arithmetic_v<T> && !std::is_unsigned_v<T> && !std::is_same_v<T, double>) ||
                                 (std::is_enum_v<T> && sizeof(T) != 1);
}  // namespace detail

// Writes what serialize functions describe.
class Writer {
 public:
  static constexpr bool loading = false;
  explicit Writer(ByteWriter& out) : out_(out) {}

  std::uint32_t version() const { return kFormatVersion; }

  template <class T>
  void operator()(const T& value, std::string_view what);
  // A field added in format version `added`: written always (this build writes kFormatVersion).
  template <class T>
  void since(std::uint32_t added, const T& value, std::string_view what) {
    static_cast<void>(added);
    (*this)(value, what);
  }
  // A field of `T`'s type removed in format version `removed`: no longer written.
  template <class T>
  void removed(std::uint32_t, const T&, std::string_view) {}
  // A value written from `current` and read into `staged`, for an owner that takes it back through
  // a setter after checks (in `if constexpr (Ar::loading)`).
  template <class T>
  void staged(const T& current, T& staged, std::string_view what) {
    static_cast<void>(staged);
    (*this)(current, what);
  }
  // A count written as 8 bytes; the reader bounds it by `item_bytes` per item.
  void count(std::size_t n, std::size_t item_bytes, std::string_view what) {
    static_cast<void>(item_bytes);
    (*this)(n, what);
  }
  // Checks that only a reader makes.
  void require(bool, std::string_view) {}
  void require_finite(double, std::string_view) {}

 private:
  ByteWriter& out_;
};

// Reads what serialize functions describe, from bytes of format `version` (1..kFormatVersion).
class Reader {
 public:
  static constexpr bool loading = true;
  Reader(ByteReader& in, std::uint32_t version) : in_(in), version_(version) {}

  std::uint32_t version() const { return version_; }

  template <class T>
  void operator()(T& value, std::string_view what);
  // A field added in format version `added`: read from bytes of that version or later; older bytes
  // leave `value` as it is (its default).
  template <class T>
  void since(std::uint32_t added, T& value, std::string_view what) {
    if (version_ >= added) (*this)(value, what);
  }
  // A field of `T`'s type removed in format version `removed`: read from older bytes and dropped.
  template <class T>
  void removed(std::uint32_t removed, T dropped, std::string_view what) {
    if (version_ < removed) (*this)(dropped, what);
  }
  template <class T>
  void staged(const T& current, T& staged, std::string_view what) {
    static_cast<void>(current);
    (*this)(staged, what);
  }
  // Reads a count into `n`, rejecting one that more than the remaining bytes could not hold at
  // `item_bytes` per item.
  void count(std::size_t& n, std::size_t item_bytes, std::string_view what) { n = in_.count(item_bytes, what); }
  // Throws ModelError "<source>: <problem>" unless `ok`.
  void require(bool ok, std::string_view problem) {
    if (!ok) in_.fail(problem);
  }
  void require_finite(double v, std::string_view what);
  [[noreturn]] void fail(std::string_view problem) const { in_.fail(problem); }
  [[noreturn]] void fail(std::initializer_list<MessagePiece> problem) const { in_.fail(problem); }

  // The bytes underneath, for checks that need to know how many remain.
  ByteReader& bytes() { return in_; }

 private:
  ByteReader& in_;
  std::uint32_t version_;
};

inline void Reader::require_finite(double v, std::string_view what) {
  if (!std::isfinite(v)) in_.fail({what, " is not a finite number"});
}

template <class T>
void Writer::operator()(const T& value, std::string_view what) {
  static_assert(!detail::kNoCodec<T>, "no wire format for this type (archive.h lists them)");
  if constexpr (std::is_same_v<T, bool>) {
    out_.boolean(value);
  } else if constexpr (std::is_enum_v<T>) {
    (*this)(static_cast<std::underlying_type_t<T>>(value), what);
  } else if constexpr (std::is_same_v<T, std::uint8_t>) {
    out_.u8(value);
  } else if constexpr (std::is_unsigned_v<T>) {
    out_.u64(static_cast<std::uint64_t>(value));
  } else if constexpr (std::is_same_v<T, double>) {
    out_.f64(value);
  } else if constexpr (std::is_same_v<T, Vector>) {
    out_.vector(value);
  } else if constexpr (std::is_same_v<T, Matrix>) {
    out_.matrix(value);
  } else if constexpr (std::is_same_v<T, std::string>) {
    out_.size(value.size());
    out_.bytes(std::span(reinterpret_cast<const std::uint8_t*>(value.data()), value.size()));
  } else if constexpr (detail::IsStdVector<T>::value) {
    out_.size(value.size());
    for (const auto& item : value) (*this)(item, what);
  } else if constexpr (detail::IsStdArray<T>::value) {
    for (const auto& item : value) (*this)(item, what);
  } else {
    serialize(*this, value);
  }
}

template <class T>
void Reader::operator()(T& value, std::string_view what) {
  static_assert(!detail::kNoCodec<T>, "no wire format for this type (archive.h lists them)");
  if constexpr (std::is_same_v<T, bool>) {
    value = in_.boolean(what);
  } else if constexpr (std::is_enum_v<T>) {
    std::underlying_type_t<T> code{};
    (*this)(code, what);
    value = static_cast<T>(code);  // whether the code names an enumerator is the owner's check
  } else if constexpr (std::is_same_v<T, std::uint8_t>) {
    value = in_.u8(what);
  } else if constexpr (std::is_unsigned_v<T>) {
    const std::uint64_t v = in_.u64(what);
    if (v > std::numeric_limits<T>::max()) {
      in_.fail({what, " holds ", v, ", more than this platform can hold"});
    }
    value = static_cast<T>(v);
  } else if constexpr (std::is_same_v<T, double>) {
    value = in_.f64(what);
  } else if constexpr (std::is_same_v<T, Vector>) {
    value = in_.vector(what);
  } else if constexpr (std::is_same_v<T, Matrix>) {
    value = in_.matrix(what);
  } else if constexpr (std::is_same_v<T, std::string>) {
    value.resize(in_.count(1, what));
    for (char& c : value) c = static_cast<char>(in_.u8(what));
  } else if constexpr (detail::IsStdVector<T>::value) {
    value.clear();
    value.resize(in_.count(detail::min_wire_bytes<typename T::value_type>(), what));
    for (auto& item : value) (*this)(item, what);
  } else if constexpr (detail::IsStdArray<T>::value) {
    for (auto& item : value) (*this)(item, what);
  } else {
    serialize(*this, value);
  }
}

}  // namespace fido::persist
