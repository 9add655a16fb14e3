// The model container: CRC-32, framing, and rejection of every truncation, every single-byte
// corruption, newer versions and other kinds; atomic file writes.
#include "persist/model_format.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <functional>
#include <string>
#include <string_view>
#include <vector>

#include "fido/errors.h"
#include "fido/rng.h"
#include "persist/byte_io.h"

namespace fido::persist {
namespace {

namespace fs = std::filesystem;

constexpr std::size_t kVersionOffset = 8;
constexpr std::size_t kKindOffset = 12;
constexpr std::size_t kSizeOffset = 16;
constexpr std::size_t kHeaderBytes = 24;

std::vector<std::uint8_t> bytes_of(std::string_view text) {
  return std::vector<std::uint8_t>(text.begin(), text.end());
}

std::vector<std::uint8_t> random_payload(std::size_t n, std::uint64_t seed) {
  Rng rng(seed);
  std::vector<std::uint8_t> payload(n);
  for (auto& b : payload) b = static_cast<std::uint8_t>(rng.next_u64());
  return payload;
}

std::uint32_t read_u32(const std::vector<std::uint8_t>& bytes, std::size_t offset) {
  std::uint32_t v = 0;
  for (int i = 0; i < 4; ++i) v |= static_cast<std::uint32_t>(bytes[offset + i]) << (8 * i);
  return v;
}

void write_u32(std::vector<std::uint8_t>& bytes, std::size_t offset, std::uint32_t v) {
  for (int i = 0; i < 4; ++i) bytes[offset + i] = static_cast<std::uint8_t>(v >> (8 * i));
}

// Recomputes the trailing CRC, as a writer of a (hypothetical) other version would.
void reseal(std::vector<std::uint8_t>& bytes) {
  const std::size_t body = bytes.size() - 4;
  write_u32(bytes, body, crc32(std::span<const std::uint8_t>(bytes.data(), body)));
}

// Runs `read`, expects ModelError starting with "<source>: ", and returns its message.
std::string model_error_message(const std::function<void()>& read, const std::string& source,
                                const std::string& context) {
  try {
    read();
    ADD_FAILURE() << context << ": no ModelError";
  } catch (const ModelError& e) {
    const std::string message = e.what();
    EXPECT_EQ(message.rfind(source + ": ", 0), 0u)
        << context << ": message '" << message << "' does not start with the source";
    return message;
  } catch (const std::exception& e) {
    ADD_FAILURE() << context << ": threw '" << e.what() << "' instead of ModelError";
  }
  return {};
}

std::string unframe_error(const std::vector<std::uint8_t>& bytes, ModelKind kind,
                          const std::string& context) {
  return model_error_message([&] { unframe_model(bytes, kind, "arm.fido"); }, "arm.fido", context);
}

bool contains(const std::string& text, std::string_view part) {
  return text.find(part) != std::string::npos;
}

// --- CRC-32 --------------------------------------------------------------------------------------

TEST(Crc32, MatchesTheStandardCheckValue) {
  EXPECT_EQ(crc32(bytes_of("123456789")), 0xCBF43926u);  // the CRC-32/IEEE "check" value
}

TEST(Crc32, MatchesOtherPublishedValues) {
  EXPECT_EQ(crc32({}), 0u);
  EXPECT_EQ(crc32(bytes_of("a")), 0xE8B7BE43u);
  EXPECT_EQ(crc32(bytes_of("The quick brown fox jumps over the lazy dog")), 0x414FA339u);
}

// --- Framing -------------------------------------------------------------------------------------

TEST(ModelFormat, FrameUnframeRoundTrips) {
  for (std::size_t n : {0u, 1u, 7u, 300u}) {
    const auto payload = random_payload(n, n + 1);
    const auto framed = frame_model(ModelKind::control_system, payload);
    ASSERT_EQ(framed.size(), kHeaderBytes + n + 4);
    const auto inside = unframe_model(framed, ModelKind::control_system, "arm.fido").payload;
    EXPECT_EQ(std::vector<std::uint8_t>(inside.begin(), inside.end()), payload);
    EXPECT_EQ(inside.data(), framed.data() + kHeaderBytes);  // a view, not a copy
  }
}

// to_bytes() frames in place to keep a microcontroller's peak heap at the learner plus its bytes;
// the result must be the very bytes frame_model() gives.
TEST(ModelFormat, FramingInPlaceEqualsFraming) {
  for (std::size_t n : {0u, 1u, 7u, 1000u}) {
    std::vector<std::uint8_t> payload(n);
    for (std::size_t i = 0; i < n; ++i) payload[i] = static_cast<std::uint8_t>(i * 37 + 11);
    // (Not insert(): GCC 12 warns falsely of -Warray-bounds on inserting an empty range.)
    std::vector<std::uint8_t> buffer(kFrameHeaderBytes + n, 0xAB);
    std::copy(payload.begin(), payload.end(), buffer.begin() + kFrameHeaderBytes);
    frame_model_in_place(ModelKind::control_system, buffer);
    EXPECT_EQ(buffer, frame_model(ModelKind::control_system, payload)) << n << " bytes";
  }
}

// The counting writer sizes exactly what the real pass writes.
TEST(ModelFormat, CountingWriterCountsWhatTheWriterWrites) {
  std::vector<std::uint8_t> bytes;
  ByteWriter real(bytes);
  ByteWriter counter;
  for (ByteWriter* w : {&real, &counter}) {
    w->u8(1);
    w->u32(2);
    w->f64(3.5);
    w->vector(Vector::Ones(3));
    w->matrix(Matrix::Zero(2, 3));
    w->bytes(std::vector<std::uint8_t>(5, 9));
  }
  EXPECT_EQ(counter.written(), bytes.size());
  EXPECT_EQ(real.written(), bytes.size());
}

// open_frame() hands the version on to the payload's readers, and the kind to a caller that
// dispatches on it; unframe_model() does the same for the kind it expects.
TEST(ModelFormat, OpenFrameGivesVersionKindAndPayload) {
  const auto payload = random_payload(20, 16);
  for (ModelKind kind : {ModelKind::control_system, ModelKind::discrete_q_learner, ModelKind::kernel_q_learner}) {
    for (std::uint32_t version = 1; version <= kFormatVersion; ++version) {
      auto framed = frame_model(kind, payload);
      write_u32(framed, kVersionOffset, version);
      reseal(framed);
      const Frame frame = open_frame(framed, "arm.fido");
      EXPECT_EQ(frame.version, version);
      EXPECT_EQ(frame.kind, kind);
      EXPECT_EQ(std::vector<std::uint8_t>(frame.payload.begin(), frame.payload.end()), payload);
      EXPECT_EQ(unframe_model(framed, kind, "arm.fido").version, version);
    }
  }
  auto unknown = frame_model(ModelKind::control_system, payload);
  write_u32(unknown, kKindOffset, 99);
  reseal(unknown);
  EXPECT_EQ(static_cast<std::uint32_t>(open_frame(unknown, "arm.fido").kind), 99u);
  EXPECT_STREQ(kind_name(open_frame(unknown, "arm.fido").kind), "an unknown kind of model");
  EXPECT_STREQ(kind_name(ModelKind::kernel_q_learner), "a KernelQLearner");
}

TEST(ModelFormat, HeaderFollowsTheDocumentedLayout) {
  const auto payload = random_payload(10, 3);
  const auto framed = frame_model(ModelKind::discrete_q_learner, payload);
  const std::vector<std::uint8_t> magic = {0x89, 'F', 'I', 'D', 'O', '\r', '\n', 0x1a};
  EXPECT_EQ(std::vector<std::uint8_t>(framed.begin(), framed.begin() + 8), magic);
  EXPECT_EQ(read_u32(framed, kVersionOffset), kFormatVersion);
  EXPECT_EQ(read_u32(framed, kKindOffset),
            static_cast<std::uint32_t>(ModelKind::discrete_q_learner));
  EXPECT_EQ(read_u32(framed, kSizeOffset), 10u);
  EXPECT_EQ(read_u32(framed, kSizeOffset + 4), 0u);
  const std::size_t body = framed.size() - 4;
  EXPECT_EQ(read_u32(framed, body), crc32(std::span<const std::uint8_t>(framed.data(), body)));
}

TEST(ModelFormat, EveryTruncationThrowsModelError) {
  const auto framed = frame_model(ModelKind::control_system, random_payload(40, 4));
  for (std::size_t length = 0; length < framed.size(); ++length) {
    const std::vector<std::uint8_t> cut(framed.begin(), framed.begin() + length);
    unframe_error(cut, ModelKind::control_system, "length " + std::to_string(length));
  }
}

TEST(ModelFormat, EverySingleByteCorruptionThrowsModelError) {
  const auto framed = frame_model(ModelKind::control_system, random_payload(40, 5));
  for (std::size_t i = 0; i < framed.size(); ++i) {
    for (int flip : {0x01, 0x10, 0x80, 0xFF}) {
      auto corrupted = framed;
      corrupted[i] = static_cast<std::uint8_t>(corrupted[i] ^ flip);
      unframe_error(corrupted, ModelKind::control_system,
                    "byte " + std::to_string(i) + " ^ " + std::to_string(flip));
    }
  }
}

TEST(ModelFormat, ExtraBytesAfterTheModelThrow) {
  auto framed = frame_model(ModelKind::control_system, random_payload(12, 6));
  framed.push_back(0);
  unframe_error(framed, ModelKind::control_system, "one extra byte");
  reseal(framed);
  unframe_error(framed, ModelKind::control_system, "one extra byte, resealed");
}

TEST(ModelFormat, ANewerVersionIsRejectedAsNewer) {
  for (std::uint32_t version : {kFormatVersion + 1, kFormatVersion + 100, 0xFFFFFFFFu}) {
    auto framed = frame_model(ModelKind::control_system, random_payload(16, 7));
    write_u32(framed, kVersionOffset, version);
    reseal(framed);
    const std::string message =
        unframe_error(framed, ModelKind::control_system, "version " + std::to_string(version));
    EXPECT_TRUE(contains(message, "newer")) << message;
    EXPECT_TRUE(contains(message, std::to_string(version))) << message;
  }
}

TEST(ModelFormat, VersionZeroIsRejected) {
  auto framed = frame_model(ModelKind::control_system, random_payload(16, 8));
  write_u32(framed, kVersionOffset, 0);
  reseal(framed);
  const std::string message = unframe_error(framed, ModelKind::control_system, "version 0");
  EXPECT_FALSE(contains(message, "newer")) << message;
}

TEST(ModelFormat, TheWrongKindIsRejected) {
  const auto framed = frame_model(ModelKind::control_system, random_payload(16, 9));
  const std::string message = unframe_error(framed, ModelKind::discrete_q_learner, "wrong kind");
  EXPECT_FALSE(contains(message, "checksum")) << "a sound file of another kind is not corrupt";

  auto unknown = framed;
  write_u32(unknown, kKindOffset, 99);
  reseal(unknown);
  unframe_error(unknown, ModelKind::control_system, "unknown kind");
  unframe_error(unknown, ModelKind::discrete_q_learner, "unknown kind");
}

TEST(ModelFormat, EachProblemHasItsOwnMessage) {
  const auto framed = frame_model(ModelKind::control_system, random_payload(16, 10));
  auto bad_magic = framed;
  bad_magic[1] = 'G';
  auto bad_crc = framed;
  bad_crc[kHeaderBytes + 3] ^= 1;
  auto newer = framed;
  write_u32(newer, kVersionOffset, kFormatVersion + 1);
  reseal(newer);
  const std::vector<std::uint8_t> truncated(framed.begin(), framed.end() - 1);

  const std::string messages[] = {
      unframe_error(bad_magic, ModelKind::control_system, "magic"),
      unframe_error(bad_crc, ModelKind::control_system, "crc"),
      unframe_error(newer, ModelKind::control_system, "newer"),
      unframe_error(truncated, ModelKind::control_system, "truncated"),
      unframe_error(framed, ModelKind::discrete_q_learner, "kind"),
  };
  for (std::size_t a = 0; a < std::size(messages); ++a) {
    for (std::size_t b = a + 1; b < std::size(messages); ++b) {
      EXPECT_NE(messages[a], messages[b]);
    }
  }
}

TEST(ModelFormat, TextIsNotAModel) {
  const auto text = bytes_of("this is a plain text file, long enough to hold a header");
  const std::string message = unframe_error(text, ModelKind::control_system, "text");
  EXPECT_FALSE(contains(message, "newer")) << message;
}

// --- Files ---------------------------------------------------------------------------------------

class ModelFiles : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::temp_directory_path() /
           ("fido_model_format_test_" + std::to_string(::getpid()) + "_" + info->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override {
    std::error_code ignored;
    fs::remove_all(dir_, ignored);
  }

  std::vector<fs::path> leftovers() const {
    std::vector<fs::path> found;
    for (const auto& entry : fs::directory_iterator(dir_)) {
      if (contains(entry.path().filename().string(), ".tmp-")) found.push_back(entry.path());
    }
    return found;
  }

  fs::path dir_;
};

TEST_F(ModelFiles, WriteThenReadRoundTrips) {
  const fs::path file = dir_ / "model.fido";
  const auto framed = frame_model(ModelKind::control_system, random_payload(1000, 11));
  write_file_atomically(file, framed);
  EXPECT_EQ(read_file(file), framed);
  EXPECT_TRUE(leftovers().empty());
}

TEST_F(ModelFiles, AnEmptyFileRoundTrips) {
  const fs::path file = dir_ / "empty.bin";
  write_file_atomically(file, {});
  EXPECT_TRUE(read_file(file).empty());
}

TEST_F(ModelFiles, WriteReplacesAnExistingFile) {
  const fs::path file = dir_ / "model.fido";
  {
    std::ofstream old(file, std::ios::binary);
    old << std::string(5000, 'x');  // longer than what replaces it
  }
  const auto first = random_payload(100, 12);
  write_file_atomically(file, first);
  EXPECT_EQ(read_file(file), first);
  const auto second = random_payload(50, 13);
  write_file_atomically(file, second);
  EXPECT_EQ(read_file(file), second);
  EXPECT_TRUE(leftovers().empty());
  std::size_t files = 0;
  for ([[maybe_unused]] const auto& entry : fs::directory_iterator(dir_)) ++files;
  EXPECT_EQ(files, 1u);
}

TEST_F(ModelFiles, WriteIntoAMissingFolderThrows) {
  const fs::path file = dir_ / "no" / "such" / "folder" / "model.fido";
  try {
    write_file_atomically(file, random_payload(10, 14));
    ADD_FAILURE() << "no ModelError";
  } catch (const ModelError& e) {
    // The message names the file (or its temporary sibling, whose name starts with the file's).
    EXPECT_EQ(std::string(e.what()).rfind(file.string(), 0), 0u) << e.what();
  }
  EXPECT_FALSE(fs::exists(file));
}

TEST_F(ModelFiles, ReadingAMissingFileNamesThePath) {
  const fs::path file = dir_ / "missing.fido";
  const std::string message =
      model_error_message([&] { read_file(file); }, file.string(), "missing file");
  EXPECT_TRUE(contains(message, file.string())) << message;
}

TEST_F(ModelFiles, ReadingAFolderThrowsModelError) {
  model_error_message([&] { read_file(dir_); }, dir_.string(), "a folder");
}

TEST_F(ModelFiles, AFileWrittenAndReadBackUnframes) {
  const fs::path file = dir_ / "learner.fido";
  const auto payload = random_payload(64, 15);
  write_file_atomically(file, frame_model(ModelKind::discrete_q_learner, payload));
  const auto bytes = read_file(file);
  const auto inside = unframe_model(bytes, ModelKind::discrete_q_learner, file.string()).payload;
  EXPECT_EQ(std::vector<std::uint8_t>(inside.begin(), inside.end()), payload);
}

}  // namespace
}  // namespace fido::persist
