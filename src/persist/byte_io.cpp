#include "persist/byte_io.h"

#include <array>
#include <bit>
#include <cstring>
#include <limits>

#include "fido/errors.h"

namespace fido::persist {

void ByteWriter::bytes(std::span<const std::uint8_t> data) {
  if (out_ != nullptr) out_->insert(out_->end(), data.begin(), data.end());
  written_ += data.size();
}

void ByteWriter::little_endian(std::uint64_t v, std::size_t n) {
  std::array<std::uint8_t, 8> le{};
  for (std::size_t i = 0; i < n; ++i) le[i] = static_cast<std::uint8_t>(v >> (8 * i));
  bytes(std::span(le).first(n));
}

void ByteWriter::u8(std::uint8_t v) { little_endian(v, 1); }

void ByteWriter::u32(std::uint32_t v) { little_endian(v, 4); }

void ByteWriter::u64(std::uint64_t v) { little_endian(v, 8); }

void ByteWriter::f64(double v) { u64(std::bit_cast<std::uint64_t>(v)); }

void ByteWriter::vector(const Vector& v) {
  size(static_cast<std::size_t>(v.size()));
  for (Eigen::Index i = 0; i < v.size(); ++i) f64(static_cast<double>(v[i]));
}

void ByteWriter::matrix(const Matrix& m) {
  size(static_cast<std::size_t>(m.rows()));
  size(static_cast<std::size_t>(m.cols()));
  for (Eigen::Index i = 0; i < m.size(); ++i) f64(static_cast<double>(m.data()[i]));
}

std::string_view MessagePiece::text(char (&digits)[20]) const {
  if (!is_number_) return text_;
  std::size_t first = sizeof digits;  // 2^64 - 1 has 20 digits
  std::uint64_t n = number_;
  do {
    digits[--first] = static_cast<char>('0' + n % 10);
    n /= 10;
  } while (n != 0);
  return {digits + first, sizeof digits - first};
}

void ByteReader::fail(std::string_view problem) const {
  fail(std::initializer_list<MessagePiece>{problem});
}

void ByteReader::fail(std::initializer_list<MessagePiece> problem) const {
  std::string message = source_;
  message += ": ";
  char digits[20];
  for (const MessagePiece& piece : problem) message += piece.text(digits);
  throw ModelError(message);
}

void ByteReader::fail_truncated(std::size_t n, std::string_view what) const {
  fail({"truncated while reading ", what, " at byte ", offset_, " (needs ", n, " more bytes, ",
        remaining(), " left)"});
}

std::uint8_t ByteReader::u8(std::string_view what) {
  need(1, what);
  return data_[offset_++];
}

std::uint32_t ByteReader::u32(std::string_view what) {
  need(4, what);
  std::uint32_t v = 0;
  for (int i = 0; i < 4; ++i) v |= static_cast<std::uint32_t>(data_[offset_++]) << (8 * i);
  return v;
}

std::uint64_t ByteReader::u64(std::string_view what) {
  need(8, what);
  std::uint64_t v = 0;
  for (int i = 0; i < 8; ++i) v |= static_cast<std::uint64_t>(data_[offset_++]) << (8 * i);
  return v;
}

double ByteReader::f64(std::string_view what) { return std::bit_cast<double>(u64(what)); }

bool ByteReader::boolean(std::string_view what) {
  const std::uint8_t v = u8(what);
  if (v > 1) fail({what, " holds ", v, ", expected 0 or 1"});
  return v == 1;
}

std::size_t ByteReader::count(std::size_t item_bytes, std::string_view what) {
  const std::uint64_t n = u64(what);
  // On a 32-bit target a 64-bit count would wrap in the cast below (2^32 became 0).
  if (n > std::numeric_limits<std::size_t>::max()) {
    fail({what, " claims ", n, " items, more than this platform can address"});
  }
  if (item_bytes > 0 && n > remaining() / item_bytes) {
    fail({what, " claims ", n, " items, more than the ", remaining(), " remaining bytes can hold"});
  }
  return static_cast<std::size_t>(n);
}

Vector ByteReader::vector(std::string_view what) {
  Vector v(static_cast<Eigen::Index>(count(8, what)));
  for (Eigen::Index i = 0; i < v.size(); ++i) v[i] = static_cast<Scalar>(f64(what));
  if (!v.allFinite()) fail({what, " holds a value that is not finite"});
  return v;
}

Matrix ByteReader::matrix(std::string_view what) {
  const std::size_t rows = count(0, what);
  const std::size_t cols = count(0, what);
  // An empty matrix has no entries to bound its other dimension, but Eigen must still index it.
  constexpr auto kMaxDim = static_cast<std::size_t>(std::numeric_limits<Eigen::Index>::max());
  if (rows > kMaxDim || cols > kMaxDim) {
    fail({what, " claims ", rows, " x ", cols, " entries, more than any matrix can have"});
  }
  if (rows != 0 && cols > remaining() / 8 / rows) {
    fail({what, " claims ", rows, " x ", cols, " entries, more than the remaining bytes can hold"});
  }
  // Found by fuzzing: Eigen walks an empty matrix's other dimension (allFinite() over 0 x 2^60
  // never returned). No dimension of a model exceeds 2^20 (the largest replay capacity), so an
  // empty matrix may not either, and reading one stays quick.
  constexpr std::size_t kMaxEmptyDim = std::size_t{1} << 20;
  if ((rows == 0 && cols > kMaxEmptyDim) || (cols == 0 && rows > kMaxEmptyDim)) {
    fail({what, " claims ", rows, " x ", cols, " entries, an empty matrix wider than any model has"});
  }
  Matrix m(static_cast<Eigen::Index>(rows), static_cast<Eigen::Index>(cols));
  for (Eigen::Index i = 0; i < m.size(); ++i) m.data()[i] = static_cast<Scalar>(f64(what));
  if (!m.allFinite()) fail({what, " holds a value that is not finite"});
  return m;
}

void ByteReader::expect_end() const {
  if (remaining() != 0) fail({remaining(), " unexpected bytes after the model"});
}

}  // namespace fido::persist
