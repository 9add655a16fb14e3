// ByteWriter / ByteReader: a round trip of every type, the little-endian layout, and reads of
// short, lying or non-finite data, each of which must throw ModelError naming the source. (The
// field types built on them, lists and strings among them: archive_test.cpp.)
#include "persist/byte_io.h"

#include <gtest/gtest.h>

#include <array>
#include <chrono>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <limits>
#include <span>
#include <string>
#include <typeinfo>
#include <vector>

#include "fido/errors.h"

namespace fido::persist {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr std::uint64_t kHuge = std::numeric_limits<std::uint64_t>::max();

// Runs `read` and expects ModelError whose message starts with "<source>: ".
void expect_model_error(const std::function<void()>& read, const std::string& source,
                        const std::string& context) {
  try {
    read();
    ADD_FAILURE() << context << ": no ModelError";
  } catch (const ModelError& e) {
    EXPECT_EQ(std::string(e.what()).rfind(source + ": ", 0), 0u)
        << context << ": message '" << e.what() << "' does not start with the source";
  } catch (const std::exception& e) {
    ADD_FAILURE() << context << ": threw " << typeid(e).name() << " (" << e.what()
                  << ") instead of ModelError";
  }
}

TEST(ByteIo, EveryTypeRoundTrips) {
  std::vector<std::uint8_t> bytes;
  ByteWriter w(bytes);
  w.u8(0xAB);
  w.u32(0xDEADBEEF);
  w.u64(0x0123456789ABCDEFull);
  w.f64(-0.0);
  w.f64(3.141592653589793);
  w.f64(std::numeric_limits<double>::denorm_min());
  w.f64(kNaN);
  w.boolean(true);
  w.boolean(false);
  w.size(12345);
  Vector v(3);
  v << 0.5, -1.0, 2e-10;
  w.vector(v);
  Matrix m(2, 3);
  m << 1, 2, 3, 4, 5, 6;
  w.matrix(m);
  w.matrix(Matrix(0, 4));
  const std::uint8_t raw[] = {9, 8, 7};
  w.bytes(raw);

  ByteReader r(bytes, "buffer");
  EXPECT_EQ(r.u8(), 0xAB);
  EXPECT_EQ(r.u32(), 0xDEADBEEFu);
  EXPECT_EQ(r.u64(), 0x0123456789ABCDEFull);
  const double negative_zero = r.f64();
  EXPECT_EQ(negative_zero, 0.0);
  EXPECT_TRUE(std::signbit(negative_zero));
  EXPECT_EQ(r.f64(), 3.141592653589793);
  EXPECT_EQ(r.f64(), std::numeric_limits<double>::denorm_min());
  EXPECT_TRUE(std::isnan(r.f64()));  // f64 passes anything through
  EXPECT_TRUE(r.boolean());
  EXPECT_FALSE(r.boolean());
  EXPECT_EQ(r.size(), 12345u);
  EXPECT_EQ(r.vector("vector"), v);
  EXPECT_EQ(r.matrix("matrix"), m);
  const Matrix empty = r.matrix("empty matrix");
  EXPECT_EQ(empty.rows(), 0);
  EXPECT_EQ(empty.cols(), 4);
  EXPECT_EQ(r.u8(), 9);
  EXPECT_EQ(r.u8(), 8);
  EXPECT_EQ(r.u8(), 7);
  EXPECT_EQ(r.remaining(), 0u);
  EXPECT_EQ(r.offset(), bytes.size());
  EXPECT_NO_THROW(r.expect_end());
}

TEST(ByteIo, IntegersAreLittleEndian) {
  std::vector<std::uint8_t> bytes;
  ByteWriter w(bytes);
  w.u32(0x01020304);
  w.u64(0x1122334455667788ull);
  w.f64(1.0);  // 0x3FF0000000000000
  const std::vector<std::uint8_t> expected = {0x04, 0x03, 0x02, 0x01, 0x88, 0x77, 0x66,
                                              0x55, 0x44, 0x33, 0x22, 0x11, 0,    0,
                                              0,    0,    0,    0,    0xF0, 0x3F};
  EXPECT_EQ(bytes, expected);
}

TEST(ByteIo, MatrixIsRowsColsThenColumnMajor) {
  std::vector<std::uint8_t> bytes;
  ByteWriter w(bytes);
  Matrix m(2, 2);
  m << 1, 2, 3, 4;
  w.matrix(m);
  ASSERT_EQ(bytes.size(), 16u + 4 * 8);
  ByteReader r(bytes, "buffer");
  EXPECT_EQ(r.u64(), 2u);
  EXPECT_EQ(r.u64(), 2u);
  EXPECT_EQ(r.f64(), 1.0);
  EXPECT_EQ(r.f64(), 3.0);  // column-major: (1,0) comes second
  EXPECT_EQ(r.f64(), 2.0);
  EXPECT_EQ(r.f64(), 4.0);
}

TEST(ByteReader, ReadingPastTheEndThrows) {
  const std::vector<std::uint8_t> seven(7, 0);
  const std::vector<std::uint8_t> none;
  expect_model_error([&] { ByteReader(none, "empty.fido").u8(); }, "empty.fido", "u8");
  expect_model_error([&] { ByteReader(none, "empty.fido").boolean(); }, "empty.fido", "boolean");
  expect_model_error([&] { ByteReader(seven, "short.fido").u64(); }, "short.fido", "u64");
  expect_model_error([&] { ByteReader(seven, "short.fido").f64(); }, "short.fido", "f64");
  expect_model_error([&] { ByteReader(seven, "short.fido").size(); }, "short.fido", "size");
  const std::vector<std::uint8_t> three(3, 0);
  expect_model_error([&] { ByteReader(three, "short.fido").u32(); }, "short.fido", "u32");

  // Reading exactly to the end is fine; one more byte is not.
  ByteReader r(seven, "short.fido");
  EXPECT_EQ(r.u32(), 0u);
  r.u8();
  r.u8();
  r.u8();
  EXPECT_EQ(r.remaining(), 0u);
  expect_model_error([&] { r.u8(); }, "short.fido", "u8 at the end");
}

TEST(ByteReader, EveryTruncationOfARecordThrows) {
  std::vector<std::uint8_t> bytes;
  ByteWriter w(bytes);
  Matrix m = Matrix::Constant(2, 3, 0.5);
  w.matrix(m);
  Vector v = Vector::Constant(2, -1);
  w.vector(v);
  for (std::size_t length = 0; length < bytes.size(); ++length) {
    const std::span<const std::uint8_t> cut(bytes.data(), length);
    expect_model_error(
        [&] {
          ByteReader r(cut, "cut.fido");
          r.matrix("matrix");
          r.vector("vector");
        },
        "cut.fido", "length " + std::to_string(length));
  }
}

TEST(ByteReader, BooleanRejectsOtherValues) {
  const std::vector<std::uint8_t> two = {2};
  expect_model_error([&] { ByteReader(two, "flag.fido").boolean(); }, "flag.fido", "2");
  const std::vector<std::uint8_t> ff = {0xFF};
  expect_model_error([&] { ByteReader(ff, "flag.fido").boolean(); }, "flag.fido", "0xFF");
}

std::vector<std::uint8_t> count_then_bytes(std::uint64_t count, std::size_t extra) {
  std::vector<std::uint8_t> bytes;
  ByteWriter w(bytes);
  w.u64(count);
  bytes.resize(bytes.size() + extra, 0);
  return bytes;
}

TEST(ByteReader, CountMustFitInTheRemainingBytes) {
  {
    const auto bytes = count_then_bytes(3, 24);
    ByteReader r(bytes, "ok.fido");
    EXPECT_EQ(r.count(8, "items"), 3u);  // exactly fits
  }
  {
    const auto bytes = count_then_bytes(4, 24);
    expect_model_error([&] { ByteReader(bytes, "lie.fido").count(8, "items"); }, "lie.fido",
                       "one too many");
  }
  {
    const auto bytes = count_then_bytes(kHuge, 100);
    expect_model_error([&] { ByteReader(bytes, "lie.fido").count(1, "items"); }, "lie.fido",
                       "2^64 - 1");
  }
  {
    const auto bytes = count_then_bytes(1, 0);
    expect_model_error([&] { ByteReader(bytes, "lie.fido").count(1, "items"); }, "lie.fido",
                       "one byte, none left");
  }
  {
    // Items of no size (a dimension) may be any count the platform can address.
    constexpr std::size_t kLargest = std::numeric_limits<std::size_t>::max();
    const auto bytes = count_then_bytes(kLargest, 0);
    EXPECT_EQ(ByteReader(bytes, "dims.fido").count(0, "dims"), kLargest);
  }
  if constexpr (std::numeric_limits<std::size_t>::max() < kHuge) {
    // Regression (32-bit targets): a larger count used to wrap in the cast to size_t.
    const auto bytes = count_then_bytes(std::uint64_t{1} << 32, 0);
    expect_model_error([&] { ByteReader(bytes, "dims.fido").count(0, "dims"); }, "dims.fido",
                       "2^32 on a 32-bit target");
  }
}

TEST(ByteReader, CountNamesWhatItWasReading) {
  const auto bytes = count_then_bytes(1000, 8);
  try {
    ByteReader(bytes, "lie.fido").count(8, "hidden widths");
    FAIL() << "no ModelError";
  } catch (const ModelError& e) {
    EXPECT_NE(std::string(e.what()).find("hidden widths"), std::string::npos) << e.what();
  }
}

TEST(ByteReader, ListsWithAbsurdCountsThrowBeforeAllocating) {
  // An allocation of 2^63 or 2^64 * 8 bytes would throw std::bad_alloc or std::length_error, not
  // ModelError: ModelError shows the count was checked first.
  for (std::uint64_t count : {kHuge, kHuge / 2, std::uint64_t{1} << 40}) {
    const auto bytes = count_then_bytes(count, 64);
    expect_model_error([&] { ByteReader(bytes, "lie.fido").vector("vector"); }, "lie.fido",
                       "vector " + std::to_string(count));
  }
}

std::vector<std::uint8_t> matrix_header(std::uint64_t rows, std::uint64_t cols, std::size_t extra) {
  std::vector<std::uint8_t> bytes;
  ByteWriter w(bytes);
  w.u64(rows);
  w.u64(cols);
  bytes.resize(bytes.size() + extra, 0);
  return bytes;
}

TEST(ByteReader, MatrixWithAbsurdDimsThrowsBeforeAllocating) {
  const std::uint64_t big = std::uint64_t{1} << 32;
  const std::uint64_t cases[][2] = {
      {big, big},                   // rows * cols overflows 64 bits
      {std::uint64_t{1} << 62, 4},  // rows * cols * 8 overflows
      {1u << 20, 1u << 20},         // 8 TiB
      {kHuge, kHuge},
      {kHuge, 1},
      {1, kHuge},
      {3, 3},      // 72 bytes, 64 present
      {kHuge, 0},  // no entries, but a dimension no matrix can have
      {0, kHuge},
      {0, (1u << 20) + 1},  // no entries, but wider than any model (the regression below)
      {(1u << 20) + 1, 0},
  };
  for (const auto& c : cases) {
    const auto bytes = matrix_header(c[0], c[1], 64);
    expect_model_error([&] { ByteReader(bytes, "lie.fido").matrix("weights"); }, "lie.fido",
                       std::to_string(c[0]) + " x " + std::to_string(c[1]));
  }
  // The same header that fits is read.
  const auto fits = matrix_header(2, 4, 64);
  EXPECT_EQ(ByteReader(fits, "ok.fido").matrix("weights").size(), 8);
}

// Regression, found by fuzzing (fuzz/regressions/*_model/timeout-*): a model whose weights matrix
// claimed 0 x 2^60 entries hung its reader, because Eigen's allFinite() walks every column of an
// empty matrix. It must be refused at once.
TEST(ByteReader, AnEmptyMatrixWithAHugeDimensionIsRejectedAtOnce) {
  for (const auto& dims : {std::array<std::uint64_t, 2>{0, std::uint64_t{1} << 60},
                           std::array<std::uint64_t, 2>{std::uint64_t{1} << 60, 0}}) {
    const auto bytes = matrix_header(dims[0], dims[1], 64);
    const auto start = std::chrono::steady_clock::now();
    expect_model_error([&] { ByteReader(bytes, "lie.fido").matrix("weights"); }, "lie.fido",
                       std::to_string(dims[0]) + " x " + std::to_string(dims[1]));
    EXPECT_LT(std::chrono::steady_clock::now() - start, std::chrono::seconds(1));
  }
  // Empty matrices up to 2^20 wide are read.
  EXPECT_EQ(ByteReader(matrix_header(0, 1u << 20, 0), "ok.fido").matrix("weights").cols(), 1 << 20);
  EXPECT_EQ(ByteReader(matrix_header(8, 0, 0), "ok.fido").matrix("weights").rows(), 8);
}

TEST(ByteReader, VectorAndMatrixRejectNonFiniteEntries) {
  for (double bad : {kNaN, kInf, -kInf}) {
    for (Eigen::Index where = 0; where < 3; ++where) {
      Vector v = Vector::Constant(3, 1.0);
      v[where] = bad;
      std::vector<std::uint8_t> vbytes;
      ByteWriter(vbytes).vector(v);
      expect_model_error([&] { ByteReader(vbytes, "bad.fido").vector("biases"); }, "bad.fido",
                         "vector entry " + std::to_string(where));

      Matrix m = Matrix::Constant(1, 3, 1.0);
      m(0, where) = bad;
      std::vector<std::uint8_t> mbytes;
      ByteWriter(mbytes).matrix(m);
      expect_model_error([&] { ByteReader(mbytes, "bad.fido").matrix("weights"); }, "bad.fido",
                         "matrix entry " + std::to_string(where));
    }
  }
}

TEST(ByteReader, ExpectEndRejectsLeftoverBytes) {
  const std::vector<std::uint8_t> bytes = {1, 2};
  ByteReader r(bytes, "extra.fido");
  r.u8();
  expect_model_error([&] { r.expect_end(); }, "extra.fido", "one byte left");
  r.u8();
  EXPECT_NO_THROW(r.expect_end());
}

TEST(ByteReader, FailPrefixesTheSource) {
  const std::vector<std::uint8_t> none;
  const ByteReader r(none, "/models/arm.fido");
  try {
    r.fail("something is off");
    FAIL() << "fail() returned";
  } catch (const ModelError& e) {
    EXPECT_EQ(std::string(e.what()), "/models/arm.fido: something is off");
  }
  EXPECT_EQ(r.source(), "/models/arm.fido");
}

// The message's exact text, numbers in decimal (fail() joins pieces instead of std::to_string).
std::string message_of(const std::function<void()>& read) {
  try {
    read();
  } catch (const ModelError& e) {
    return e.what();
  }
  return "no ModelError";
}

TEST(ByteReader, MessagesWriteNumbersInDecimal) {
  const std::vector<std::uint8_t> none;
  const ByteReader r(none, "m.fido");
  EXPECT_EQ(message_of([&] { r.fail({"a ", std::uint64_t{0}, " b ", kHuge, " c ", std::uint8_t{7}, "."}); }),
            "m.fido: a 0 b 18446744073709551615 c 7.");
  EXPECT_EQ(message_of([&] { r.fail({std::size_t{10}, std::string(" ten"), std::string_view(" and")}); }),
            "m.fido: 10 ten and");

  const std::vector<std::uint8_t> three = {1, 2, 3};
  EXPECT_EQ(message_of([&] { ByteReader(three, "t.fido").u64("the seed"); }),
            "t.fido: truncated while reading the seed at byte 0 (needs 8 more bytes, 3 left)");
  const std::vector<std::uint8_t> flag = {2};
  EXPECT_EQ(message_of([&] { ByteReader(flag, "f.fido").boolean("pending flag"); }),
            "f.fido: pending flag holds 2, expected 0 or 1");
  std::vector<std::uint8_t> lying;
  ByteWriter(lying).u64(1000);
  EXPECT_EQ(message_of([&] { ByteReader(lying, "c.fido").count(8, "replay size"); }),
            "c.fido: replay size claims 1000 items, more than the 0 remaining bytes can hold");
  std::vector<std::uint8_t> big;
  ByteWriter wb(big);
  wb.u64(3);
  wb.u64(kHuge);
  EXPECT_EQ(message_of([&] { ByteReader(big, "x.fido").matrix("weights"); }),
            sizeof(std::size_t) == 8
                ? "x.fido: weights claims 3 x 18446744073709551615 entries, more than any matrix can have"
                : "x.fido: weights claims 18446744073709551615 items, more than this platform can address");
  EXPECT_EQ(message_of([&] {
              ByteReader rr(three, "e.fido");
              rr.u8();
              rr.expect_end();
            }),
            "e.fido: 2 unexpected bytes after the model");
}

}  // namespace
}  // namespace fido::persist
