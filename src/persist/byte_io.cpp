#include "persist/byte_io.h"

#include <bit>
#include <cmath>
#include <cstring>
#include <limits>

#include "fido/errors.h"

namespace fido::persist {

void ByteWriter::u32(std::uint32_t v) {
  for (int i = 0; i < 4; ++i) put(static_cast<std::uint8_t>(v >> (8 * i)));
}

void ByteWriter::u64(std::uint64_t v) {
  for (int i = 0; i < 8; ++i) put(static_cast<std::uint8_t>(v >> (8 * i)));
}

void ByteWriter::f64(double v) { u64(std::bit_cast<std::uint64_t>(v)); }

void ByteWriter::doubles(std::span<const double> values) {
  size(values.size());
  for (double v : values) f64(v);
}

void ByteWriter::sizes(std::span<const std::size_t> values) {
  size(values.size());
  for (std::size_t v : values) size(v);
}

void ByteWriter::vector(const Vector& v) {
  size(static_cast<std::size_t>(v.size()));
  for (Eigen::Index i = 0; i < v.size(); ++i) f64(static_cast<double>(v[i]));
}

void ByteWriter::matrix(const Matrix& m) {
  size(static_cast<std::size_t>(m.rows()));
  size(static_cast<std::size_t>(m.cols()));
  for (Eigen::Index i = 0; i < m.size(); ++i) f64(static_cast<double>(m.data()[i]));
}

void ByteReader::fail(std::string_view problem) const {
  throw ModelError(source_ + ": " + std::string(problem));
}

void ByteReader::need(std::size_t n, std::string_view what) {
  if (remaining() < n) {
    fail("truncated while reading " + std::string(what) + " at byte " + std::to_string(offset_) +
         " (needs " + std::to_string(n) + " more bytes, " + std::to_string(remaining()) + " left)");
  }
}

std::uint8_t ByteReader::u8() {
  need(1, "a byte");
  return data_[offset_++];
}

std::uint32_t ByteReader::u32() {
  need(4, "a 32-bit value");
  std::uint32_t v = 0;
  for (int i = 0; i < 4; ++i) v |= static_cast<std::uint32_t>(data_[offset_++]) << (8 * i);
  return v;
}

std::uint64_t ByteReader::u64() {
  need(8, "a 64-bit value");
  std::uint64_t v = 0;
  for (int i = 0; i < 8; ++i) v |= static_cast<std::uint64_t>(data_[offset_++]) << (8 * i);
  return v;
}

double ByteReader::f64() { return std::bit_cast<double>(u64()); }

double ByteReader::finite_f64(std::string_view what) {
  const double v = f64();
  if (!std::isfinite(v)) fail(std::string(what) + " is not a finite number");
  return v;
}

bool ByteReader::boolean() {
  const std::uint8_t v = u8();
  if (v > 1) fail("a flag holds " + std::to_string(v) + ", expected 0 or 1");
  return v == 1;
}

std::size_t ByteReader::count(std::size_t item_bytes, std::string_view what) {
  const std::uint64_t n = u64();
  // On a 32-bit target a 64-bit count would wrap in the cast below (2^32 became 0).
  if (n > std::numeric_limits<std::size_t>::max()) {
    fail(std::string(what) + " claims " + std::to_string(n) +
         " items, more than this platform can address");
  }
  if (item_bytes > 0 && n > remaining() / item_bytes) {
    fail(std::string(what) + " claims " + std::to_string(n) + " items, more than the " +
         std::to_string(remaining()) + " remaining bytes can hold");
  }
  return static_cast<std::size_t>(n);
}

std::vector<double> ByteReader::doubles(std::string_view what) {
  std::vector<double> out(count(8, what));
  for (double& v : out) v = f64();
  return out;
}

std::vector<std::size_t> ByteReader::sizes(std::string_view what) {
  std::vector<std::size_t> out(count(8, what));
  for (std::size_t& v : out) v = size();
  return out;
}

Vector ByteReader::vector(std::string_view what) {
  Vector v(static_cast<Eigen::Index>(count(8, what)));
  for (Eigen::Index i = 0; i < v.size(); ++i) v[i] = static_cast<Scalar>(f64());
  if (!v.allFinite()) fail(std::string(what) + " holds a value that is not finite");
  return v;
}

Matrix ByteReader::matrix(std::string_view what) {
  const std::size_t rows = count(0, what);
  const std::size_t cols = count(0, what);
  // An empty matrix has no entries to bound its other dimension, but Eigen must still index it.
  constexpr auto kMaxDim = static_cast<std::size_t>(std::numeric_limits<Eigen::Index>::max());
  if (rows > kMaxDim || cols > kMaxDim) {
    fail(std::string(what) + " claims " + std::to_string(rows) + " x " + std::to_string(cols) +
         " entries, more than any matrix can have");
  }
  if (rows != 0 && cols > remaining() / 8 / rows) {
    fail(std::string(what) + " claims " + std::to_string(rows) + " x " + std::to_string(cols) +
         " entries, more than the remaining bytes can hold");
  }
  Matrix m(static_cast<Eigen::Index>(rows), static_cast<Eigen::Index>(cols));
  for (Eigen::Index i = 0; i < m.size(); ++i) m.data()[i] = static_cast<Scalar>(f64());
  if (!m.allFinite()) fail(std::string(what) + " holds a value that is not finite");
  return m;
}

void ByteReader::expect_end() const {
  if (remaining() != 0) fail(std::to_string(remaining()) + " unexpected bytes after the model");
}

}  // namespace fido::persist
