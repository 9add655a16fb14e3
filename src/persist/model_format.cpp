#include "persist/model_format.h"

#include <array>
#include <atomic>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <system_error>

#include "fido/errors.h"
#include "persist/byte_io.h"

#if defined(__unix__) || defined(__APPLE__)
#include <fcntl.h>
#include <unistd.h>
#define FIDO_HAVE_POSIX_IO 1
#endif

namespace fido::persist {
namespace {

constexpr std::array<std::uint8_t, 8> kMagic = {0x89, 'F', 'I', 'D', 'O', '\r', '\n', 0x1a};
constexpr std::size_t kHeaderBytes = 24;
constexpr std::size_t kTrailerBytes = 4;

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

const char* kind_name(std::uint32_t kind) {
  switch (kind) {
    case static_cast<std::uint32_t>(ModelKind::control_system): return "a Fido ControlSystem";
    case static_cast<std::uint32_t>(ModelKind::discrete_q_learner): return "a DiscreteQLearner";
    default: return "an unknown kind of model";
  }
}

[[noreturn]] void io_fail(const std::filesystem::path& file, const std::string& what) {
  throw ModelError(file.string() + ": " + what + ": " + std::strerror(errno));
}

}  // namespace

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

std::span<const std::uint8_t> unframe_model(std::span<const std::uint8_t> bytes, ModelKind kind,
                                            const std::string& source) {
  ByteReader r(bytes, source);
  if (bytes.size() < kHeaderBytes + kTrailerBytes) {
    if (bytes.size() >= kMagic.size() && std::memcmp(bytes.data(), kMagic.data(), 8) != 0) {
      r.fail("not a Fido model (bad magic number)");
    }
    r.fail("truncated: " + std::to_string(bytes.size()) + " bytes is shorter than any model (" +
           std::to_string(kHeaderBytes + kTrailerBytes) + ")");
  }
  if (std::memcmp(bytes.data(), kMagic.data(), kMagic.size()) != 0) {
    r.fail("not a Fido model (bad magic number)");
  }
  for (std::size_t i = 0; i < kMagic.size(); ++i) r.u8();
  const std::uint32_t version = r.u32();
  if (version > kFormatVersion) {
    r.fail("model format version " + std::to_string(version) +
           " is newer than this build of Fido reads (version " + std::to_string(kFormatVersion) +
           "); upgrade Fido to load it");
  }
  if (version == 0) r.fail("model format version 0 is not valid");
  const std::uint32_t found_kind = r.u32();
  const std::uint64_t payload = r.u64();
  const std::uint64_t expected = bytes.size() - kHeaderBytes - kTrailerBytes;
  if (payload > expected) {
    r.fail("truncated: the header promises " + std::to_string(payload) + " payload bytes but only " +
           std::to_string(expected) + " are present");
  }
  if (payload < expected) {
    r.fail(std::to_string(expected - payload) + " unexpected bytes after the model");
  }
  const std::size_t body = kHeaderBytes + static_cast<std::size_t>(payload);
  ByteReader trailer(bytes.subspan(body), source);
  const std::uint32_t stored = trailer.u32();
  const std::uint32_t actual = crc32(bytes.first(body));
  if (stored != actual) r.fail("corrupted: checksum mismatch");
  if (found_kind != static_cast<std::uint32_t>(kind)) {
    r.fail(std::string("holds ") + kind_name(found_kind) + ", not " +
           kind_name(static_cast<std::uint32_t>(kind)));
  }
  return bytes.subspan(kHeaderBytes, static_cast<std::size_t>(payload));
}

void write_file_atomically(const std::filesystem::path& file, std::span<const std::uint8_t> bytes) {
  // The name is unique to this process and call, and O_EXCL refuses to reuse a file that another
  // writer left behind, so two savers can never rename each other's half-written file into place.
  static std::atomic<unsigned> counter{0};
  std::filesystem::path tmp = file;
#if defined(FIDO_HAVE_POSIX_IO)
  tmp += ".tmp-" + std::to_string(::getpid()) + "-" + std::to_string(counter.fetch_add(1));
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0644);
  if (fd < 0) io_fail(tmp, "cannot create");
  std::size_t written = 0;
  while (written < bytes.size()) {
    const ssize_t n = ::write(fd, bytes.data() + written, bytes.size() - written);
    if (n < 0) {
      if (errno == EINTR) continue;
      const int saved = errno;
      ::close(fd);
      ::unlink(tmp.c_str());
      errno = saved;
      io_fail(tmp, "cannot write");
    }
    written += static_cast<std::size_t>(n);
  }
  const bool synced = ::fsync(fd) == 0;
  const int sync_error = errno;
  const bool closed = ::close(fd) == 0;
  if (!synced || !closed) {
    const int saved = synced ? errno : sync_error;
    ::unlink(tmp.c_str());
    errno = saved;
    io_fail(tmp, "cannot flush");
  }
#else
  tmp += ".tmp-" + std::to_string(counter.fetch_add(1));
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
    out.flush();
    if (!out) {
      std::error_code ignored;
      std::filesystem::remove(tmp, ignored);
      throw ModelError(tmp.string() + ": cannot write");
    }
  }
#endif
  std::error_code ec;
  std::filesystem::rename(tmp, file, ec);
  if (ec) {
    std::error_code ignored;
    std::filesystem::remove(tmp, ignored);
    throw ModelError(file.string() + ": cannot replace: " + ec.message());
  }
}

std::vector<std::uint8_t> read_file(const std::filesystem::path& file) {
  // A folder opens as a stream on POSIX, and its "size" can be absurd (ext4 reports 2^63 - 1).
  std::error_code ec;
  if (std::filesystem::is_directory(file, ec)) {
    errno = EISDIR;
    io_fail(file, "cannot read");
  }
  std::ifstream in(file, std::ios::binary);
  if (!in) io_fail(file, "cannot open");
  in.seekg(0, std::ios::end);
  const std::streamoff size = in.tellg();
  if (size < 0) io_fail(file, "cannot read");
  in.seekg(0, std::ios::beg);
  std::vector<std::uint8_t> bytes(static_cast<std::size_t>(size));
  in.read(reinterpret_cast<char*>(bytes.data()), size);
  if (!in) io_fail(file, "cannot read");
  return bytes;
}

}  // namespace fido::persist
