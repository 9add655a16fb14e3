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

#if defined(FIDO_HAVE_POSIX_IO)
namespace {

// Writes all of `bytes` to `fd`; false (errno set) on failure.
bool write_all(int fd, std::span<const std::uint8_t> bytes) {
  std::size_t written = 0;
  while (written < bytes.size()) {
    const ssize_t n = ::write(fd, bytes.data() + written, bytes.size() - written);
    if (n < 0) {
      if (errno == EINTR) continue;
      return false;
    }
    written += static_cast<std::size_t>(n);
  }
  return true;
}

// Writes and flushes `bytes` to a new file in `folder` that has no name yet (Linux's O_TMPFILE),
// then names it `tmp`. A crash before that leaves nothing behind. Returns false when the system
// or the file system cannot make such a file, so that the caller writes a named one instead;
// throws ModelError when writing fails.
bool write_unnamed(const std::filesystem::path& folder, const std::filesystem::path& tmp,
                   std::span<const std::uint8_t> bytes) {
#if defined(O_TMPFILE)
  const int fd = ::open(folder.c_str(), O_TMPFILE | O_WRONLY | O_CLOEXEC, 0644);
  if (fd < 0) return false;
  if (!write_all(fd, bytes) || ::fsync(fd) != 0) {
    const int saved = errno;
    ::close(fd);
    errno = saved;
    io_fail(tmp, "cannot write");
  }
  const std::string self = "/proc/self/fd/" + std::to_string(fd);
  const bool linked = ::linkat(AT_FDCWD, self.c_str(), AT_FDCWD, tmp.c_str(), AT_SYMLINK_FOLLOW) == 0;
  ::close(fd);
  return linked;
#else
  (void)folder, (void)tmp, (void)bytes;
  return false;
#endif
}

void write_named(const std::filesystem::path& tmp, std::span<const std::uint8_t> bytes) {
  // O_EXCL refuses to reuse a file that another writer left behind, so two savers can never
  // rename each other's half-written file into place.
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0644);
  if (fd < 0) io_fail(tmp, "cannot create");
  if (!write_all(fd, bytes) || ::fsync(fd) != 0) {
    const int saved = errno;
    ::close(fd);
    ::unlink(tmp.c_str());
    errno = saved;
    io_fail(tmp, "cannot write");
  }
  if (::close(fd) != 0) {
    const int saved = errno;
    ::unlink(tmp.c_str());
    errno = saved;
    io_fail(tmp, "cannot flush");
  }
}

// Flushes the folder's entries, so that a power cut after the rename cannot bring back the old
// file. A file system that cannot flush folders says EINVAL; nothing more can be done there.
void sync_folder(const std::filesystem::path& folder, const std::filesystem::path& file) {
  const int fd = ::open(folder.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (fd < 0) io_fail(file, "replaced, but cannot open its folder to flush it");
  const bool synced = ::fsync(fd) == 0 || errno == EINVAL;
  const int saved = errno;
  ::close(fd);
  errno = saved;
  if (!synced) io_fail(file, "replaced, but cannot flush its folder");
}

}  // namespace
#endif

void write_file_atomically(const std::filesystem::path& file, std::span<const std::uint8_t> bytes) {
  // The temporary name is unique to this process and call.
  static std::atomic<unsigned> counter{0};
  std::filesystem::path tmp = file;
#if defined(FIDO_HAVE_POSIX_IO)
  tmp += ".tmp-" + std::to_string(::getpid()) + "-" + std::to_string(counter.fetch_add(1));
  const std::filesystem::path folder = file.has_parent_path() ? file.parent_path() : ".";
  if (!write_unnamed(folder, tmp, bytes)) write_named(tmp, bytes);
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
#if defined(FIDO_HAVE_POSIX_IO)
  sync_folder(folder, file);
#endif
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
