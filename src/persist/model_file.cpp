// The model container's file functions (FIDO_WITH_FILESYSTEM): atomic write and whole-file read,
// and the public fido::write_model_file (model_file.h). Left out of builds without a file system
// (bare-metal boards use to_bytes / from_bytes).
#include "persist/model_format.h"

#include "fido/model_file.h"

#include <atomic>
#include <cerrno>
#include <cstring>
#include <fstream>
#include <string>
#include <system_error>

#include "fido/errors.h"

#if defined(__unix__) || defined(__APPLE__)
#include <fcntl.h>
#include <unistd.h>
#define FIDO_HAVE_POSIX_IO 1
#endif

namespace fido::persist {
namespace {

[[noreturn]] void io_fail(const std::filesystem::path& file, const std::string& what) {
  throw ModelError(file.string() + ": " + what + ": " + std::strerror(errno));
}

}  // namespace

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

namespace fido {

void write_model_file(const std::filesystem::path& file, std::span<const std::uint8_t> bytes) {
  persist::write_file_atomically(file, bytes);
}

}  // namespace fido
