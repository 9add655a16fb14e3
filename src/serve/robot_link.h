// A byte stream to a robot, read and written a line at a time with deadlines: the transports of
// docs/robot-protocol.md ("exec:", "serial:", "tcp:") open one, and ProtocolRobot speaks the
// protocol over it. Every failure (a timeout, the other end closing, an over-long line, an I/O
// error) throws fido::serve::RobotFault with a message a person can act on.
#pragma once

#include <atomic>
#include <chrono>
#include <functional>
#include <memory>
#include <string>
#include <string_view>

#include "fido/serve/protocol_robot.h"

namespace fido::serve {

// read_line() ran out of time: the robot is silent or slow (a fault the caller words).
class RobotTimeout : public RobotFault {
 public:
  using RobotFault::RobotFault;
};

// A flag another thread raises to make every wait of a RobotLink that watches it (a read, a
// write, a TCP connect, an exec: program's reaping) return at once. It is a pipe whose read end
// polls readable while raised, so that poll() wakes for it beside the robot's descriptor.
class Interrupter {
 public:
  // Throws RobotFault when no pipe can be made.
  Interrupter();
  ~Interrupter();
  Interrupter(const Interrupter&) = delete;
  Interrupter& operator=(const Interrupter&) = delete;

  // Any thread; async-signal-safe apart from the atomic. Idempotent.
  void raise() noexcept;
  // The thread that waits: lowers the flag (drains the pipe).
  void clear() noexcept;
  bool raised() const noexcept { return raised_.load(std::memory_order_acquire); }
  int fd() const noexcept { return fd_[0]; }

 private:
  int fd_[2] = {-1, -1};
  std::atomic<bool> raised_{false};
};

class RobotLink {
 public:
  using Clock = std::chrono::steady_clock;

  virtual ~RobotLink();
  RobotLink(const RobotLink&) = delete;
  RobotLink& operator=(const RobotLink&) = delete;

  // Writes `line` and a newline by `deadline`. Throws RobotInterrupted when the interrupter is
  // raised before the first byte went (after that, the line is finished, so that the robot never
  // reads half a line).
  void write_line(std::string_view line, Clock::time_point deadline);
  // The next line, without its newline (and a '\r' before it), read by `deadline`. Lines longer
  // than protocol::kMaxLineBytes are a fault. Throws RobotInterrupted when the interrupter is
  // raised while it waits; bytes already read are kept for the next call.
  std::string read_line(Clock::time_point deadline);
  // Watched by every wait from now on; nullptr (the default) for none. Not owned.
  void watch(const Interrupter* interrupter) noexcept { interrupter_ = interrupter; }
  // Whether bytes the robot sent are waiting unread: a line Fido did not ask for.
  bool has_unread();
  // Ends the link: an exec: program is told to stop and reaped (stdin closed, then SIGTERM, then
  // SIGKILL, each after a bounded wait). Idempotent; never throws.
  virtual void close() noexcept;
  // Why the other end went away, for a fault's message ("the robot program exited with status
  // 3"); by default "the robot closed the link".
  virtual std::string why_closed();

 protected:
  // Takes the descriptors (the same one for both ways on a serial port or a socket).
  RobotLink(int read_fd, int write_fd);
  void close_descriptors() noexcept;

  int read_fd_ = -1;
  int write_fd_ = -1;
  const Interrupter* interrupter_ = nullptr;

 private:
  std::string buffer_;  // bytes read past the last line
};

// Whether a serial port can be opened at `baud` (docs/robot-protocol.md lists the rates).
bool supported_baud(int baud);

// Opens the link `address` names: starts the program, opens and configures the serial port or
// connects the socket, within `timeout`. Throws RobotFault naming the address when it cannot,
// RobotInterrupted when `interrupter` (may be null) is raised first. `log` receives each line an
// exec: program writes to its stderr. The link watches `interrupter`.
std::unique_ptr<RobotLink> open_robot_link(const RobotAddress& address,
                                           std::chrono::milliseconds timeout,
                                           const std::function<void(std::string_view)>& log,
                                           const Interrupter* interrupter = nullptr);

}  // namespace fido::serve
