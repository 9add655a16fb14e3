// Little-endian binary encoding for model files, independent of the host's byte order and word
// size. ByteReader checks every read against the bytes that remain, and every length against what
// those bytes could hold, so a corrupted length cannot make it allocate wildly or read past the end;
// every failure throws ModelError naming the source.
#pragma once

#include <concepts>
#include <cstddef>
#include <cstdint>
#include <initializer_list>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "fido/scalar.h"

namespace fido::persist {

class ByteWriter {
 public:
  // Appends to `out`.
  explicit ByteWriter(std::vector<std::uint8_t>& out) : out_(&out) {}
  // Writes nothing and only counts (written()): sizes a buffer before the real pass, so that a
  // small heap never holds a buffer's geometric growth.
  ByteWriter() = default;

  // Every write is a call that ends in bytes(), kept out of line: inlined, each byte's push_back
  // and the vector's growth path were copied into every serialize function (1.6 KB of a
  // Cortex-M4 firmware; docs/small-hardware.md, the core's code budget).
  void u8(std::uint8_t v);
  void u32(std::uint32_t v);
  void u64(std::uint64_t v);
  void f64(double v);
  void boolean(bool v) { u8(v ? 1 : 0); }
  void size(std::size_t v) { u64(static_cast<std::uint64_t>(v)); }
  void vector(const Vector& v);  // length + entries as f64
  void matrix(const Matrix& m);  // rows, cols + column-major entries as f64
  [[gnu::noinline]] void bytes(std::span<const std::uint8_t> data);
  // Bytes written (or counted) by this writer.
  std::size_t written() const { return written_; }

 private:
  // The low `n` bytes of `v`, least significant first.
  [[gnu::noinline]] void little_endian(std::uint64_t v, std::size_t n);
  std::vector<std::uint8_t>* out_ = nullptr;
  std::size_t written_ = 0;
};

// One piece of a ModelError's message: text, or an unsigned number written in decimal.
// ByteReader::fail({what, " claims ", n, " items"}) joins them in one out-of-line function, so a
// check's failure costs a few stores where it is made; a chain of std::string operator+ and
// std::to_string was copied, with its clean-up code, into every check (docs/small-hardware.md, the
// core's code budget).
class MessagePiece {
 public:
  MessagePiece(const char* text) : text_(text) {}
  MessagePiece(std::string_view text) : text_(text) {}
  MessagePiece(const std::string& text) : text_(text) {}
  template <std::unsigned_integral T>
    requires(!std::same_as<T, bool> && !std::same_as<T, char>)
  MessagePiece(T number) : number_(number), is_number_(true) {}

  // The text, or the number's decimal digits written into `digits`.
  std::string_view text(char (&digits)[20]) const;

 private:
  std::string_view text_;
  std::uint64_t number_ = 0;
  bool is_number_ = false;
};

class ByteReader {
 public:
  ByteReader(std::span<const std::uint8_t> data, std::string source)
      : data_(data), source_(std::move(source)) {}

  // `what` names the value in the message of a failed read.
  std::uint8_t u8(std::string_view what = "a byte");
  std::uint32_t u32(std::string_view what = "a 32-bit value");
  std::uint64_t u64(std::string_view what = "a 64-bit value");
  double f64(std::string_view what = "a 64-bit value");
  bool boolean(std::string_view what = "a flag");
  // A count of items of `item_bytes` each that must still fit in what remains.
  std::size_t count(std::size_t item_bytes, std::string_view what);
  std::size_t size() { return static_cast<std::size_t>(u64()); }
  Vector vector(std::string_view what);
  Matrix matrix(std::string_view what);

  std::size_t remaining() const { return data_.size() - offset_; }
  std::size_t offset() const { return offset_; }
  const std::string& source() const { return source_; }
  // Throws ModelError "<source>: <problem>".
  [[noreturn]] void fail(std::string_view problem) const;
  // Throws ModelError "<source>: " followed by the pieces.
  [[noreturn]] void fail(std::initializer_list<MessagePiece> problem) const;
  // Throws unless every byte was consumed.
  void expect_end() const;

 private:
  void need(std::size_t n, std::string_view what) {
    if (remaining() < n) fail_truncated(n, what);
  }
  // Out of line, so that every read carries a call, not the message's construction.
  [[noreturn, gnu::noinline]] void fail_truncated(std::size_t n, std::string_view what) const;
  std::span<const std::uint8_t> data_;
  std::size_t offset_ = 0;
  std::string source_;
};

}  // namespace fido::persist
