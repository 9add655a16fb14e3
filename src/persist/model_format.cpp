#include "persist/model_format.h"

#include <algorithm>
#include <array>
#include <cstring>

#include "fido/assert.h"
#include "fido/errors.h"
#include "persist/byte_io.h"

namespace fido::persist {
namespace {

constexpr std::array<std::uint8_t, 8> kMagic = {0x89, 'F', 'I', 'D', 'O', '\r', '\n', 0x1a};
constexpr std::size_t kHeaderBytes = kFrameHeaderBytes;
constexpr std::size_t kTrailerBytes = kFrameTrailerBytes;

constexpr std::array<std::uint32_t, 256> make_crc_table() {
  std::array<std::uint32_t, 256> table{};
  for (std::uint32_t i = 0; i < 256; ++i) {
    std::uint32_t c = i;
    for (int k = 0; k < 8; ++k) c = (c & 1) ? 0xEDB88320u ^ (c >> 1) : c >> 1;
    table[i] = c;
  }
  return table;
}
constexpr auto kCrcTable = make_crc_table();

}  // namespace

const char* kind_name(ModelKind kind) {
  switch (kind) {
    case ModelKind::control_system: return "a Fido ControlSystem";
    case ModelKind::discrete_q_learner: return "a DiscreteQLearner";
    case ModelKind::kernel_q_learner: return "a KernelQLearner";
  }
  return "an unknown kind of model";
}

std::string_view writer_name() { return "fido " FIDO_VERSION_STRING; }

std::uint32_t crc32(std::span<const std::uint8_t> data) {
  std::uint32_t c = 0xFFFFFFFFu;
  for (std::uint8_t byte : data) c = kCrcTable[(c ^ byte) & 0xFFu] ^ (c >> 8);
  return c ^ 0xFFFFFFFFu;
}

std::vector<std::uint8_t> frame_model(ModelKind kind, std::span<const std::uint8_t> payload) {
  std::vector<std::uint8_t> out;
  out.reserve(kHeaderBytes + payload.size() + kTrailerBytes);
  ByteWriter w(out);
  w.bytes(kMagic);
  w.u32(kFormatVersion);
  w.u32(static_cast<std::uint32_t>(kind));
  w.size(payload.size());
  w.bytes(payload);
  w.u32(crc32(out));
  return out;
}

void frame_model_in_place(ModelKind kind, std::vector<std::uint8_t>& buffer) {
  FIDO_ASSERT(buffer.size() >= kHeaderBytes);
  std::vector<std::uint8_t> header;
  header.reserve(kHeaderBytes);
  ByteWriter w(header);
  w.bytes(kMagic);
  w.u32(kFormatVersion);
  w.u32(static_cast<std::uint32_t>(kind));
  w.size(buffer.size() - kHeaderBytes);
  std::copy(header.begin(), header.end(), buffer.begin());
  const std::uint32_t crc = crc32(buffer);
  ByteWriter trailer(buffer);
  trailer.u32(crc);
}

Frame open_frame(std::span<const std::uint8_t> bytes, const std::string& source) {
  ByteReader r(bytes, source);
  if (bytes.size() < kHeaderBytes + kTrailerBytes) {
    if (bytes.size() >= kMagic.size() && std::memcmp(bytes.data(), kMagic.data(), 8) != 0) {
      r.fail("not a Fido model (bad magic number)");
    }
    r.fail({"truncated: ", bytes.size(), " bytes is shorter than any model (", kHeaderBytes + kTrailerBytes,
            ")"});
  }
  if (std::memcmp(bytes.data(), kMagic.data(), kMagic.size()) != 0) {
    r.fail("not a Fido model (bad magic number)");
  }
  for (std::size_t i = 0; i < kMagic.size(); ++i) r.u8();
  const std::uint32_t version = r.u32();
  if (version > kFormatVersion) {
    r.fail({"model format version ", version, " is newer than this build of Fido reads (version ",
            kFormatVersion, "); upgrade Fido to load it"});
  }
  if (version == 0) r.fail("model format version 0 is not valid");
  const std::uint32_t found_kind = r.u32();
  const std::uint64_t payload = r.u64();
  const std::uint64_t expected = bytes.size() - kHeaderBytes - kTrailerBytes;
  if (payload > expected) {
    r.fail({"truncated: the header promises ", payload, " payload bytes but only ", expected,
            " are present"});
  }
  if (payload < expected) {
    r.fail({expected - payload, " unexpected bytes after the model"});
  }
  const std::size_t body = kHeaderBytes + static_cast<std::size_t>(payload);
  ByteReader trailer(bytes.subspan(body), source);
  const std::uint32_t stored = trailer.u32();
  const std::uint32_t actual = crc32(bytes.first(body));
  if (stored != actual) r.fail("corrupted: checksum mismatch");
  return {version, static_cast<ModelKind>(found_kind),
          bytes.subspan(kHeaderBytes, static_cast<std::size_t>(payload))};
}

Frame unframe_model(std::span<const std::uint8_t> bytes, ModelKind kind, const std::string& source) {
  const Frame frame = open_frame(bytes, source);
  if (frame.kind != kind) {
    ByteReader(bytes, source).fail({"holds ", kind_name(frame.kind), ", not ", kind_name(kind)});
  }
  return frame;
}

}  // namespace fido::persist
