// Writer / Reader (persist/archive.h): every field type round trips with the documented wire
// format; lying counts, truncations, values too large for their type and failed checks throw
// ModelError naming the source; since() and removed() read what each format version holds.
#include "persist/archive.h"

#include <gtest/gtest.h>

#include <array>
#include <cstdint>
#include <functional>
#include <limits>
#include <span>
#include <string>
#include <vector>

#include "fido/errors.h"
#include "persist/byte_io.h"

namespace fido::persist {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr std::uint64_t kHuge = std::numeric_limits<std::uint64_t>::max();
using Bytes = std::vector<std::uint8_t>;

enum class Colour : std::uint8_t { red = 0, green = 1 };

// A composite type, described once as the learners' types are.
struct Record {
  bool flag = false;
  std::uint8_t small = 0;
  Colour colour = Colour::red;
  std::size_t count = 0;
  std::uint64_t seed = 0;
  double value = 0;
  Vector v;
  Matrix m;
  std::string text;
  std::vector<double> list;
  std::vector<std::size_t> widths;
  std::vector<std::vector<double>> nested;
  std::array<std::uint64_t, 4> words{};
};

template <class Ar, Persisted<Record> R>
void serialize(Ar& ar, R& r) {
  ar(r.flag, "flag");
  ar(r.small, "small");
  ar(r.colour, "colour");
  ar(r.count, "count");
  ar(r.seed, "seed");
  ar(r.value, "value");
  ar(r.v, "v");
  ar(r.m, "m");
  ar(r.text, "text");
  ar(r.list, "list");
  ar(r.widths, "widths");
  ar(r.nested, "nested");
  ar(r.words, "words");
}

Record sample() {
  Record r;
  r.flag = true;
  r.small = 0xAB;
  r.colour = Colour::green;
  r.count = 12345;
  r.seed = 0x0123456789ABCDEFull;
  r.value = -2.5;
  r.v = Vector::Constant(3, 0.5);
  r.m = Matrix::Constant(2, 3, -1.0);
  r.text = "fido 0.1.0";
  r.list = {1.5, -2.25, 1e300};
  r.widths = {0, 7, 1u << 20};
  r.nested = {{1.0}, {}, {2.0, 3.0}};
  r.words = {1, 2, 3, 4};
  return r;
}

template <class T>
Bytes write(const T& value) {
  Bytes bytes;
  ByteWriter out(bytes);
  Writer ar(out);
  ar(value, "value");
  return bytes;
}

template <class T>
T read(const Bytes& bytes, std::uint32_t version = kFormatVersion) {
  ByteReader in(bytes, "test.fido");
  Reader ar(in, version);
  T value{};
  ar(value, "value");
  in.expect_end();
  return value;
}

// Runs `read` and expects ModelError whose message starts with "test.fido: "; returns it.
std::string model_error(const std::function<void()>& read, const std::string& context) {
  try {
    read();
    ADD_FAILURE() << context << ": no ModelError";
  } catch (const ModelError& e) {
    EXPECT_EQ(std::string(e.what()).rfind("test.fido: ", 0), 0u) << context << ": " << e.what();
    return e.what();
  } catch (const std::exception& e) {
    ADD_FAILURE() << context << ": threw " << e.what() << " instead of ModelError";
  }
  return {};
}

TEST(Archive, ACompositeRoundTrips) {
  const Record a = sample();
  const Record b = read<Record>(write(a));
  EXPECT_EQ(b.flag, a.flag);
  EXPECT_EQ(b.small, a.small);
  EXPECT_EQ(b.colour, a.colour);
  EXPECT_EQ(b.count, a.count);
  EXPECT_EQ(b.seed, a.seed);
  EXPECT_EQ(b.value, a.value);
  EXPECT_EQ(b.v, a.v);
  EXPECT_EQ(b.m, a.m);
  EXPECT_EQ(b.text, a.text);
  EXPECT_EQ(b.list, a.list);
  EXPECT_EQ(b.widths, a.widths);
  EXPECT_EQ(b.nested, a.nested);
  EXPECT_EQ(b.words, a.words);
}

// The counting writer (ByteWriter()) sizes exactly what the real pass writes.
TEST(Archive, CountingWriterCountsWhatItWrites) {
  ByteWriter counter;
  Writer ar(counter);
  ar(sample(), "record");
  EXPECT_EQ(counter.written(), write(sample()).size());
}

// The wire format archive.h documents, which old files hold.
TEST(Archive, WireFormatIsTheDocumentedOne) {
  EXPECT_EQ(write(true), (Bytes{1}));
  EXPECT_EQ(write(Colour::green), (Bytes{1}));
  EXPECT_EQ(write(std::uint8_t{7}), (Bytes{7}));
  EXPECT_EQ(write(std::size_t{0x0102}), (Bytes{2, 1, 0, 0, 0, 0, 0, 0}));  // 8 bytes everywhere
  EXPECT_EQ(write(std::uint32_t{5}), (Bytes{5, 0, 0, 0, 0, 0, 0, 0}));
  EXPECT_EQ(write(1.0), (Bytes{0, 0, 0, 0, 0, 0, 0xF0, 0x3F}));
  EXPECT_EQ(write(std::string("ab")), (Bytes{2, 0, 0, 0, 0, 0, 0, 0, 'a', 'b'}));
  Bytes list;
  ByteWriter expected(list);
  expected.u64(2);
  expected.f64(0.5);
  expected.f64(-1.0);
  EXPECT_EQ(write(std::vector<double>{0.5, -1.0}), list);
  EXPECT_EQ(write(std::array<std::uint64_t, 2>{3, 4}).size(), 16u);  // no length
}

TEST(Archive, EveryTruncationThrows) {
  const Bytes bytes = write(sample());
  for (std::size_t length = 0; length < bytes.size(); ++length) {
    const Bytes cut(bytes.begin(), bytes.begin() + static_cast<std::ptrdiff_t>(length));
    model_error([&] { read<Record>(cut); }, "length " + std::to_string(length));
  }
}

Bytes count_then_zeros(std::uint64_t count, std::size_t extra) {
  Bytes bytes;
  ByteWriter(bytes).u64(count);
  bytes.resize(bytes.size() + extra, 0);
  return bytes;
}

// An allocation of 2^63 or 2^64 * 8 bytes would throw std::bad_alloc or std::length_error, not
// ModelError: ModelError shows the count was checked first.
TEST(Archive, ListsWithAbsurdCountsThrowBeforeAllocating) {
  for (std::uint64_t count : {kHuge, kHuge / 2, std::uint64_t{1} << 40, std::uint64_t{9}}) {
    const Bytes bytes = count_then_zeros(count, 64);
    const std::string c = std::to_string(count);
    model_error([&] { read<std::vector<double>>(bytes); }, "doubles " + c);
    model_error([&] { read<std::vector<std::size_t>>(bytes); }, "sizes " + c);
    model_error([&] { read<std::vector<std::vector<double>>>(bytes); }, "nested " + c);
    model_error([&] { read<std::vector<Record>>(bytes); }, "records " + c);
    if (count > 64) model_error([&] { read<std::string>(bytes); }, "string " + c);
  }
  EXPECT_EQ(read<std::vector<double>>(count_then_zeros(8, 64)).size(), 8u);  // exactly fits
}

TEST(Archive, AValueTooLargeForItsTypeIsRejected) {
  // The wire holds 8 bytes for any unsigned integer; a narrower type must refuse what it cannot
  // hold instead of wrapping (a std::size_t on a 32-bit target, here a std::uint32_t).
  const Bytes big = write(std::uint64_t{1} << 32);
  const std::string m = model_error([&] { read<std::uint32_t>(big); }, "2^32 into 32 bits");
  EXPECT_NE(m.find("value"), std::string::npos) << m;
  EXPECT_EQ(read<std::uint32_t>(write(std::uint64_t{0xFFFFFFFF})), 0xFFFFFFFFu);
  if constexpr (std::numeric_limits<std::size_t>::max() < kHuge) {
    model_error([&] { read<std::size_t>(big); }, "2^32 into a 32-bit size_t");
  }
}

TEST(Archive, ABoolMustBeZeroOrOne) {
  model_error([&] { read<bool>(Bytes{2}); }, "2");
  EXPECT_TRUE(read<bool>(Bytes{1}));
}

TEST(Archive, TruncationMessagesNameTheField) {
  const Bytes bytes = write(sample());
  const Bytes cut(bytes.begin(), bytes.begin() + 5);  // inside `count`
  const std::string m = model_error([&] { read<Record>(cut); }, "cut in count");
  EXPECT_NE(m.find("truncated while reading count"), std::string::npos) << m;
}

TEST(Archive, ChecksThrowOnlyWhenReading) {
  Bytes bytes;
  ByteWriter out(bytes);
  Writer w(out);
  EXPECT_NO_THROW(w.require(false, "never checked"));
  EXPECT_NO_THROW(w.require_finite(kNaN, "never checked"));
  ByteReader in(bytes, "test.fido");
  Reader r(in, kFormatVersion);
  EXPECT_NO_THROW(r.require(true, "fine"));
  const std::string m = model_error([&] { r.require(false, "the count is off"); }, "require");
  EXPECT_EQ(m, "test.fido: the count is off");
  for (double bad : {kNaN, kInf, -kInf}) {
    const std::string f = model_error([&] { r.require_finite(bad, "uncertainty"); }, "finite");
    EXPECT_EQ(f, "test.fido: uncertainty is not a finite number");
  }
  EXPECT_NO_THROW(r.require_finite(-1e300, "uncertainty"));
}

// --- Versions ------------------------------------------------------------------------------------

// A type as it might evolve: `added` came in version 5, `dropped` left in version 7.
struct Evolving {
  std::uint64_t first = 0;
  double added = 0.25;  // what files older than version 5 load with
  std::uint64_t last = 0;
};

template <class Ar, Persisted<Evolving> E>
void serialize(Ar& ar, E& e) {
  ar(e.first, "first");
  ar.since(5, e.added, "added");
  ar.removed(7, double{}, "dropped");
  ar(e.last, "last");
}

// Bytes as a writer of `version` wrote them, by hand: first, [added], [dropped], last.
Bytes evolving_bytes(std::uint32_t version) {
  Bytes bytes;
  ByteWriter w(bytes);
  w.u64(11);
  if (version >= 5) w.f64(0.75);
  if (version < 7) w.f64(99.0);
  w.u64(22);
  return bytes;
}

Evolving read_evolving(std::uint32_t version) {
  const Bytes bytes = evolving_bytes(version);
  ByteReader in(bytes, "test.fido");
  Reader ar(in, version);
  EXPECT_EQ(ar.version(), version);
  Evolving e;
  ar(e, "evolving");
  in.expect_end();
  return e;
}

TEST(ArchiveVersions, AFieldAddedLaterLoadsItsDefaultFromOlderBytes) {
  const Evolving old = read_evolving(4);
  EXPECT_EQ(old.first, 11u);
  EXPECT_EQ(old.added, 0.25);
  EXPECT_EQ(old.last, 22u);
  EXPECT_EQ(read_evolving(5).added, 0.75);
  EXPECT_EQ(read_evolving(6).last, 22u);
}

TEST(ArchiveVersions, AFieldRemovedIsReadFromOlderBytesAndDropped) {
  EXPECT_EQ(read_evolving(6).last, 22u);  // `dropped` was read past
  EXPECT_EQ(read_evolving(7).last, 22u);  // and is not there any more
  EXPECT_EQ(read_evolving(8).added, 0.75);
}

TEST(ArchiveVersions, AWriterWritesTodaysFields) {
  Evolving e;
  e.first = 11;
  e.added = 0.75;
  e.last = 22;
  Bytes bytes;
  ByteWriter out(bytes);
  Writer ar(out);
  EXPECT_EQ(ar.version(), kFormatVersion);
  ar(e, "evolving");
  // first, added, last: a writer writes the fields of the type as it is now.
  Bytes expected;
  ByteWriter w(expected);
  w.u64(11);
  w.f64(0.75);
  w.u64(22);
  EXPECT_EQ(bytes, expected);
}

}  // namespace
}  // namespace fido::persist
