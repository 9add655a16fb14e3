// A real robot, in any language, behind the Robot interface: it speaks the robot protocol
// (docs/robot-protocol.md) over a program's stdin and stdout ("exec:"), a serial port ("serial:")
// or a TCP connection ("tcp:"). Its hello gives the spec: one state dimension per sensor, each
// reading normalised from its declared range to [-1, 1], and the actuators' ranges as the action
// box. Every protocol error, timeout or lost link is a RobotFault; after one, reconnect() starts
// the program again or reopens the link.
#pragma once

#include <chrono>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "fido/serve/robot.h"
#include "fido/serve/robot_protocol.h"

namespace fido::serve {

// Where the robot is: `--robot`'s text.
struct RobotAddress {
  enum class Kind { exec, serial, tcp };
  Kind kind = Kind::exec;
  std::string command;  // exec: run by /bin/sh -c
  std::string device;   // serial: the port's path
  int baud = 115200;    // serial
  std::string host;     // tcp
  int port = 0;         // tcp
  std::string text;     // as given, for messages

  // "exec:COMMAND", "serial:DEVICE[,baud=N]" or "tcp:HOST:PORT" (HOST may be "[v6]"). Throws
  // std::invalid_argument saying what is wrong, for another form, an empty part, a baud rate
  // other than those docs/robot-protocol.md lists or a port outside [1, 65535].
  static RobotAddress parse(std::string_view text);
  // "exec", "serial" or "tcp".
  std::string_view transport() const;
};

struct ProtocolRobotOptions {
  // How long an act's answer may take (--robot-timeout), in [1 ms, 60 s].
  std::chrono::milliseconds answer_timeout{500};
  // How long the hello and first sense may take after the link opens: a program starting, an
  // Arduino resetting as its port opens.
  std::chrono::milliseconds hello_timeout{10000};
  // A reading at most this share of its sensor's range outside the range is clamped into it and
  // counted (clamped_readings()); farther out it is a fault. In [0, 1] (--sensor-tolerance).
  double sensor_tolerance = 0.02;
  // Receives each line an exec: program writes to its stderr (already prefixed "robot: "). The
  // default writes it to this process's stderr.
  std::function<void(std::string_view)> log;
};

class RobotLink;
class Interrupter;

class ProtocolRobot final : public Robot {
 public:
  // Opens the link and reads the hello and the first sense. Throws RobotFault when the link
  // cannot be opened or the robot breaks the protocol, std::invalid_argument for bad options.
  ProtocolRobot(RobotAddress address, ProtocolRobotOptions options = {});
  // Sends stop and closes the link (the program is reaped, within about 2 s at most).
  ~ProtocolRobot() override;

  const RobotSpec& spec() const override { return spec_; }
  const protocol::Hello& hello() const { return hello_; }
  // The last sense, normalised; no exchange.
  std::vector<double> sense() override;
  // One exchange: sends act, reads exactly one sense. A fault closes the link (after sending stop
  // when it can) and throws RobotFault; until reconnect(), every call throws again.
  void act(std::span<const double> action) override;
  void stop() noexcept override;
  std::optional<double> take_reward() override;
  std::vector<double> readings() const override { return raw_; }
  std::uint64_t clamped_readings() const override { return clamped_; }
  // Opens the link again and reads a new hello, which must describe the same robot (the same
  // sensors and actuator box; names may change). Throws RobotFault when it cannot.
  void reconnect() override;
  // Any thread. An act waiting for its answer gives up (the link stays open: the late answer is
  // read and dropped by the next act); a reconnect waiting for its connect or hello gives up and
  // closes that link (an exec: program is killed rather than waited for). Either throws
  // RobotInterrupted, as does every act or reconnect until clear_interrupt().
  void interrupt() noexcept override;
  void clear_interrupt() noexcept override;

 private:
  void connect();
  // Reads and drops the answer to an act that interrupt() cut short.
  void drop_late_answer();
  // normalised_ from raw_, each sensor's range mapped to [-1, 1].
  void normalise_readings();
  [[noreturn]] void fault(const std::string& what);

  RobotAddress address_;
  ProtocolRobotOptions options_;
  std::unique_ptr<Interrupter> interrupter_;
  std::unique_ptr<RobotLink> link_;
  bool answer_pending_ = false;  // an act's answer is still to come
  protocol::Hello hello_;
  RobotSpec spec_;
  std::vector<double> raw_, normalised_;
  std::optional<double> reward_;
  std::uint64_t clamped_ = 0;
};

}  // namespace fido::serve
