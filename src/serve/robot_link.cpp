#include "robot_link.h"

#include <fcntl.h>
#include <netdb.h>
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <poll.h>
#include <pthread.h>
#include <signal.h>
#include <spawn.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <termios.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <cstring>
#include <iostream>
#include <thread>
#include <utility>

#include "fido/serve/robot_protocol.h"

extern char** environ;

namespace fido::serve {
namespace {

using Clock = RobotLink::Clock;

std::string errno_text(int error) { return std::strerror(error); }

void set_nonblocking(int fd) {
  const int flags = fcntl(fd, F_GETFL);
  if (flags < 0 || fcntl(fd, F_SETFL, flags | O_NONBLOCK) < 0) {
    throw RobotFault(std::string("fcntl: ") + errno_text(errno));
  }
}

// Milliseconds until `deadline` for poll(), at least 0.
int poll_timeout(Clock::time_point deadline) {
  const auto left =
      std::chrono::duration_cast<std::chrono::milliseconds>(deadline - Clock::now()).count();
  return static_cast<int>(std::clamp<long long>(left, 0, 60'000));
}

enum class Wait { ready, timeout, interrupted };

// Waits for `events` on `fd` until `deadline`, or until `interrupter` (may be null) is raised.
Wait wait_for(int fd, short events, Clock::time_point deadline, const Interrupter* interrupter) {
  for (;;) {
    if (interrupter != nullptr && interrupter->raised()) return Wait::interrupted;
    pollfd p[2] = {{fd, events, 0}, {interrupter ? interrupter->fd() : -1, POLLIN, 0}};
    const int n = poll(p, interrupter ? 2 : 1, poll_timeout(deadline));
    if (n > 0) {
      if (p[0].revents != 0) return Wait::ready;
      continue;  // the interrupter: checked at the top
    }
    if (n == 0) {
      if (Clock::now() >= deadline) return Wait::timeout;
      continue;
    }
    if (errno != EINTR) throw RobotFault(std::string("poll: ") + errno_text(errno));
  }
}

[[noreturn]] void interrupted() { throw RobotInterrupted("interrupted by STOP"); }

// write() with SIGPIPE blocked on this thread, so that a robot that went away is an EPIPE here
// rather than a signal that ends the program; a SIGPIPE it raised is taken back before returning.
ssize_t write_without_sigpipe(int fd, const char* data, std::size_t size) {
  sigset_t pipe_signal, old;
  sigemptyset(&pipe_signal);
  sigaddset(&pipe_signal, SIGPIPE);
  pthread_sigmask(SIG_BLOCK, &pipe_signal, &old);
  const ssize_t n = write(fd, data, size);
  const int error = errno;
  if (n < 0 && error == EPIPE) {
    const timespec no_wait{0, 0};
    while (sigtimedwait(&pipe_signal, nullptr, &no_wait) > 0) {
    }
  }
  pthread_sigmask(SIG_SETMASK, &old, nullptr);
  errno = error;
  return n;
}

// --- exec: ----------------------------------------------------------------------------------------

// A program started through /bin/sh -c, in a process group of its own, speaking over its stdin and
// stdout; a thread passes its stderr on, line by line, to the log.
class ProcessLink final : public RobotLink {
 public:
  ProcessLink(pid_t pid, int to_child, int from_child, int child_stderr,
              std::function<void(std::string_view)> log)
      : RobotLink(from_child, to_child), pid_(pid) {
    stderr_thread_ = std::thread([fd = child_stderr, log = std::move(log)] {
      std::string pending;
      char chunk[4096];
      for (;;) {
        const ssize_t n = read(fd, chunk, sizeof chunk);
        if (n < 0 && errno == EINTR) continue;
        if (n <= 0) break;
        pending.append(chunk, static_cast<std::size_t>(n));
        std::size_t start = 0;
        for (std::size_t end; (end = pending.find('\n', start)) != std::string::npos;
             start = end + 1) {
          log("robot: " + pending.substr(start, std::min<std::size_t>(end - start, 1024)));
        }
        pending.erase(0, start);
        if (pending.size() > 1024) {  // a long line without a newline: pass it on in pieces
          log("robot: " + pending);
          pending.clear();
        }
      }
      if (!pending.empty()) log("robot: " + pending);
      ::close(fd);
    });
  }

  ~ProcessLink() override { close(); }

  void close() noexcept override {
    if (pid_ <= 0) return;
    // Closing its stdin tells a well-behaved program to stop; then SIGTERM, then SIGKILL, to the
    // whole process group (the shell and what it started).
    close_descriptors();
    if (!wait_exit(std::chrono::milliseconds(1000))) {
      kill(-pid_, SIGTERM);
      if (!wait_exit(std::chrono::milliseconds(1000))) {
        kill(-pid_, SIGKILL);
        int status = 0;
        while (waitpid(pid_, &status, 0) < 0 && errno == EINTR) {
        }
        record(status);
      }
    }
    // Children the shell left behind keep the stderr pipe open: end them too.
    kill(-pid_, SIGKILL);
    pid_ = -1;
    if (stderr_thread_.joinable()) stderr_thread_.join();
  }

  std::string why_closed() override {
    if (pid_ > 0 && !exited_) wait_exit(std::chrono::milliseconds(200));
    if (!exited_) return "the robot program closed its stdout";
    if (WIFEXITED(exit_status_)) {
      return "the robot program exited with status " + std::to_string(WEXITSTATUS(exit_status_));
    }
    if (WIFSIGNALED(exit_status_)) {
      return "the robot program was killed by signal " + std::to_string(WTERMSIG(exit_status_));
    }
    return "the robot program ended";
  }

 private:
  // Waits up to `limit` for the program to exit; a raised interrupter (a STOP) cuts the wait
  // short, so that the program is killed rather than waited for.
  bool wait_exit(std::chrono::milliseconds limit) noexcept {
    if (exited_) return true;
    const auto deadline = Clock::now() + limit;
    for (;;) {
      int status = 0;
      const pid_t r = waitpid(pid_, &status, WNOHANG);
      if (r == pid_) {
        record(status);
        return true;
      }
      if (r < 0 && errno != EINTR) return exited_ = true;  // not our child any more
      if (Clock::now() >= deadline) return false;
      if (interrupter_ != nullptr && interrupter_->raised()) return false;
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
  }

  void record(int status) noexcept {
    exited_ = true;
    exit_status_ = status;
  }

  pid_t pid_;
  bool exited_ = false;
  int exit_status_ = 0;
  std::thread stderr_thread_;
};

// Closes both ends of a pipe that was not handed on.
struct PipePair {
  int fd[2] = {-1, -1};
  PipePair() {
    if (pipe2(fd, O_CLOEXEC) != 0) throw RobotFault(std::string("pipe: ") + errno_text(errno));
  }
  ~PipePair() {
    for (int f : fd) {
      if (f >= 0) ::close(f);
    }
  }
  int take(int end) { return std::exchange(fd[end], -1); }
};

std::unique_ptr<RobotLink> spawn(const RobotAddress& address,
                                 const std::function<void(std::string_view)>& log) {
  PipePair in, out, err;  // the child's stdin, stdout, stderr
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_adddup2(&actions, in.fd[0], STDIN_FILENO);
  posix_spawn_file_actions_adddup2(&actions, out.fd[1], STDOUT_FILENO);
  posix_spawn_file_actions_adddup2(&actions, err.fd[1], STDERR_FILENO);
  posix_spawnattr_t attributes;
  posix_spawnattr_init(&attributes);
  // Its own process group (so that it can be stopped as a whole, and a Ctrl-C meant for Fido is
  // not), no blocked signals (`fido serve` blocks SIGINT and SIGTERM for sigwait) and default
  // handlers.
  sigset_t none, defaults;
  sigemptyset(&none);
  sigemptyset(&defaults);
  for (int s : {SIGPIPE, SIGINT, SIGTERM, SIGXFSZ}) sigaddset(&defaults, s);
  posix_spawnattr_setsigmask(&attributes, &none);
  posix_spawnattr_setsigdefault(&attributes, &defaults);
  posix_spawnattr_setpgroup(&attributes, 0);
  posix_spawnattr_setflags(&attributes, POSIX_SPAWN_SETSIGMASK | POSIX_SPAWN_SETSIGDEF |
                                            POSIX_SPAWN_SETPGROUP);
  std::string command = address.command;
  char sh[] = "/bin/sh";
  char dash_c[] = "-c";
  char* argv[] = {sh, dash_c, command.data(), nullptr};
  pid_t pid = 0;
  const int error = posix_spawn(&pid, "/bin/sh", &actions, &attributes, argv, environ);
  posix_spawn_file_actions_destroy(&actions);
  posix_spawnattr_destroy(&attributes);
  if (error != 0) {
    throw RobotFault("cannot start " + address.text + ": " + errno_text(error));
  }
  const int to_child = in.take(1), from_child = out.take(0), child_stderr = err.take(0);
  set_nonblocking(to_child);
  set_nonblocking(from_child);
  auto sink = log ? log : [](std::string_view line) { std::cerr << line << std::endl; };
  return std::make_unique<ProcessLink>(pid, to_child, from_child, child_stderr, std::move(sink));
}

// --- serial: and tcp: -------------------------------------------------------------------------------

class DescriptorLink final : public RobotLink {
 public:
  DescriptorLink(int fd, std::string closed) : RobotLink(fd, fd), closed_(std::move(closed)) {}
  ~DescriptorLink() override { close(); }
  std::string why_closed() override { return closed_; }

 private:
  std::string closed_;
};

struct BaudRate {
  int baud;
  speed_t speed;
};
constexpr BaudRate kBaudRates[] = {{9600, B9600},     {19200, B19200},   {38400, B38400},
                                   {57600, B57600},   {115200, B115200}, {230400, B230400},
                                   {460800, B460800}, {921600, B921600}};

speed_t baud_constant(int baud) {
  for (const BaudRate& r : kBaudRates) {
    if (r.baud == baud) return r.speed;
  }
  throw std::invalid_argument("unsupported baud rate " + std::to_string(baud));
}

std::unique_ptr<RobotLink> open_serial(const RobotAddress& address) {
  const int fd = open(address.device.c_str(), O_RDWR | O_NOCTTY | O_NONBLOCK | O_CLOEXEC);
  if (fd < 0) throw RobotFault("cannot open " + address.device + ": " + errno_text(errno));
  termios tty{};
  if (tcgetattr(fd, &tty) != 0) {
    const int error = errno;
    ::close(fd);
    throw RobotFault(address.device + " is not a serial port: " + errno_text(error));
  }
  // Raw bytes, 8N1, no flow control, no modem control lines. VMIN 1 with O_NONBLOCK: a read
  // without data fails with EAGAIN, so that a read of 0 bytes means the port hung up (with VMIN 0
  // it would mean either).
  cfmakeraw(&tty);
  tty.c_cflag |= CLOCAL | CREAD;
  tty.c_cflag &= ~(CSTOPB | PARENB | CRTSCTS);
  tty.c_iflag &= ~(IXON | IXOFF | IXANY);
  tty.c_cc[VMIN] = 1;
  tty.c_cc[VTIME] = 0;
  const speed_t speed = baud_constant(address.baud);
  cfsetispeed(&tty, speed);
  cfsetospeed(&tty, speed);
  if (tcsetattr(fd, TCSANOW, &tty) != 0) {
    const int error = errno;
    ::close(fd);
    throw RobotFault("cannot configure " + address.device + ": " + errno_text(error));
  }
  tcflush(fd, TCIOFLUSH);  // what the board sent before anyone listened
  return std::make_unique<DescriptorLink>(fd, address.device + " closed (the board was unplugged?)");
}

std::unique_ptr<RobotLink> connect_tcp(const RobotAddress& address,
                                       std::chrono::milliseconds timeout,
                                       const Interrupter* interrupter) {
  addrinfo hints{};
  hints.ai_family = AF_UNSPEC;
  hints.ai_socktype = SOCK_STREAM;
  addrinfo* found = nullptr;
  const std::string port = std::to_string(address.port);
  const int rc = getaddrinfo(address.host.c_str(), port.c_str(), &hints, &found);
  if (rc != 0) throw RobotFault("cannot resolve " + address.host + ": " + gai_strerror(rc));
  const auto deadline = Clock::now() + timeout;
  std::string last_error = "no address";
  for (addrinfo* a = found; a != nullptr; a = a->ai_next) {
    const int fd = socket(a->ai_family, a->ai_socktype | SOCK_NONBLOCK | SOCK_CLOEXEC,
                          a->ai_protocol);
    if (fd < 0) {
      last_error = errno_text(errno);
      continue;
    }
    int error = 0;
    if (connect(fd, a->ai_addr, a->ai_addrlen) != 0) {
      error = errno;
      if (error == EINPROGRESS) {
        error = ETIMEDOUT;
        Wait w = Wait::timeout;
        try {
          w = wait_for(fd, POLLOUT, deadline, interrupter);
        } catch (...) {
          ::close(fd);
          freeaddrinfo(found);
          throw;
        }
        if (w == Wait::interrupted) {
          ::close(fd);
          freeaddrinfo(found);
          interrupted();
        }
        if (w == Wait::ready) {
          socklen_t size = sizeof error;
          getsockopt(fd, SOL_SOCKET, SO_ERROR, &error, &size);
        }
      }
    }
    if (error == 0) {
      freeaddrinfo(found);
      const int one = 1;
      setsockopt(fd, IPPROTO_TCP, TCP_NODELAY, &one, sizeof one);
      return std::make_unique<DescriptorLink>(fd, "the robot at " + address.host + ":" + port +
                                                      " closed the connection");
    }
    last_error = errno_text(error);
    ::close(fd);
  }
  freeaddrinfo(found);
  throw RobotFault("cannot connect to " + address.host + ":" + port + ": " + last_error);
}

}  // namespace

bool supported_baud(int baud) {
  for (const BaudRate& r : kBaudRates) {
    if (r.baud == baud) return true;
  }
  return false;
}

RobotLink::RobotLink(int read_fd, int write_fd) : read_fd_(read_fd), write_fd_(write_fd) {}

RobotLink::~RobotLink() { close_descriptors(); }

void RobotLink::close() noexcept { close_descriptors(); }

std::string RobotLink::why_closed() { return "the robot closed the link"; }

void RobotLink::close_descriptors() noexcept {
  if (write_fd_ >= 0 && write_fd_ != read_fd_) ::close(write_fd_);
  if (read_fd_ >= 0) ::close(read_fd_);
  read_fd_ = write_fd_ = -1;
}

void RobotLink::write_line(std::string_view line, Clock::time_point deadline) {
  if (write_fd_ < 0) throw RobotFault("the link to the robot is closed");
  std::string data(line);
  data += '\n';
  std::size_t sent = 0;
  if (interrupter_ != nullptr && interrupter_->raised()) interrupted();
  while (sent < data.size()) {
    const ssize_t n = write_without_sigpipe(write_fd_, data.data() + sent, data.size() - sent);
    if (n > 0) {
      sent += static_cast<std::size_t>(n);
      continue;
    }
    if (n < 0 && errno == EINTR) continue;
    if (n < 0 && (errno == EAGAIN || errno == EWOULDBLOCK)) {
      // Half a line would garble the next one: once a byte went, only the deadline ends this.
      const Wait w = wait_for(write_fd_, POLLOUT, deadline, sent == 0 ? interrupter_ : nullptr);
      if (w == Wait::interrupted) interrupted();
      if (w == Wait::timeout) {
        throw RobotFault("the robot did not read what Fido sent (" + protocol::quote(line) + ")");
      }
      continue;
    }
    if (n < 0 && (errno == EPIPE || errno == ECONNRESET || errno == EIO)) {
      throw RobotFault(why_closed());
    }
    throw RobotFault(std::string("writing to the robot: ") + errno_text(errno));
  }
}

std::string RobotLink::read_line(Clock::time_point deadline) {
  if (read_fd_ < 0) throw RobotFault("the link to the robot is closed");
  char chunk[4096];
  for (;;) {
    if (const std::size_t end = buffer_.find('\n'); end != std::string::npos) {
      if (end > protocol::kMaxLineBytes) break;
      std::string line = buffer_.substr(0, end);
      buffer_.erase(0, end + 1);
      if (!line.empty() && line.back() == '\r') line.pop_back();
      return line;
    }
    if (buffer_.size() > protocol::kMaxLineBytes) break;
    const ssize_t n = read(read_fd_, chunk, sizeof chunk);
    if (n > 0) {
      buffer_.append(chunk, static_cast<std::size_t>(n));
      continue;
    }
    if (n == 0) throw RobotFault(why_closed());
    if (errno == EINTR) continue;
    if (errno == EAGAIN || errno == EWOULDBLOCK) {
      const Wait w = wait_for(read_fd_, POLLIN, deadline, interrupter_);
      if (w == Wait::interrupted) interrupted();
      if (w == Wait::timeout) throw RobotTimeout("timeout");
      continue;
    }
    if (errno == EIO || errno == ECONNRESET) throw RobotFault(why_closed());
    throw RobotFault(std::string("reading from the robot: ") + errno_text(errno));
  }
  const std::string start = buffer_.substr(0, 120);
  buffer_.clear();
  throw RobotFault("the robot sent a line longer than " + std::to_string(protocol::kMaxLineBytes) +
                   " bytes: " + protocol::quote(start));
}

bool RobotLink::has_unread() {
  if (!buffer_.empty()) return true;
  if (read_fd_ < 0) return false;
  pollfd p{read_fd_, POLLIN, 0};
  return poll(&p, 1, 0) > 0 && (p.revents & (POLLIN | POLLHUP | POLLERR)) != 0;
}

std::unique_ptr<RobotLink> open_robot_link(const RobotAddress& address,
                                           std::chrono::milliseconds timeout,
                                           const std::function<void(std::string_view)>& log,
                                           const Interrupter* interrupter) {
  if (interrupter != nullptr && interrupter->raised()) interrupted();
  std::unique_ptr<RobotLink> link;
  switch (address.kind) {
    case RobotAddress::Kind::exec: link = spawn(address, log); break;
    case RobotAddress::Kind::serial: link = open_serial(address); break;
    case RobotAddress::Kind::tcp: link = connect_tcp(address, timeout, interrupter); break;
  }
  if (!link) throw std::logic_error("open_robot_link: unknown transport");
  link->watch(interrupter);
  return link;
}

Interrupter::Interrupter() {
  if (pipe2(fd_, O_CLOEXEC | O_NONBLOCK) != 0) {
    throw RobotFault(std::string("pipe: ") + errno_text(errno));
  }
}

Interrupter::~Interrupter() {
  for (int f : fd_) {
    if (f >= 0) ::close(f);
  }
}

void Interrupter::raise() noexcept {
  raised_.store(true, std::memory_order_release);
  const char byte = 1;
  // A full pipe is already readable: a failed write loses nothing.
  [[maybe_unused]] const ssize_t n = ::write(fd_[1], &byte, 1);
}

void Interrupter::clear() noexcept {
  raised_.store(false, std::memory_order_release);
  char sink[64];
  while (::read(fd_[0], sink, sizeof sink) > 0) {
  }
}

}  // namespace fido::serve
