#include "fido/serve/protocol_robot.h"

#include <memory>
#include <stdexcept>
#include <utility>

#include "robot_link.h"

namespace fido::serve {
namespace {

using Clock = RobotLink::Clock;
constexpr auto kStopTimeout = std::chrono::milliseconds(200);

bool all_digits(std::string_view text) {
  if (text.empty() || text.size() > 9) return false;
  for (char c : text) {
    if (c < '0' || c > '9') return false;
  }
  return true;
}

RobotSpec spec_of(const protocol::Hello& hello, std::string_view transport) {
  RobotSpec spec;
  spec.name = hello.name;
  spec.transport = std::string(transport);
  spec.sensor_dims = hello.sensors.size();
  for (const protocol::Sensor& s : hello.sensors) spec.sensors.push_back({s.name, s.min, s.max, 0.0});
  for (const protocol::Actuator& a : hello.actuators) {
    spec.action_min.push_back(a.min);
    spec.action_max.push_back(a.max);
    spec.stop_action.push_back(a.stop);
    spec.actuators.push_back({a.name, a.min, a.max, a.stop});
  }
  spec.watchdog_ms = hello.watchdog_ms;
  return spec;
}

std::string ms(std::chrono::milliseconds t) { return std::to_string(t.count()) + " ms"; }

}  // namespace

RobotAddress RobotAddress::parse(std::string_view text) {
  RobotAddress a;
  a.text = std::string(text);
  const auto colon = text.find(':');
  const std::string_view scheme = text.substr(0, colon);
  const std::string_view rest = colon == std::string_view::npos ? "" : text.substr(colon + 1);
  if (colon == std::string_view::npos || (scheme != "exec" && scheme != "serial" && scheme != "tcp")) {
    throw std::invalid_argument("a robot is sim, exec:COMMAND, serial:DEVICE[,baud=N] or "
                                "tcp:HOST:PORT, not '" + a.text + "'");
  }
  if (rest.empty()) throw std::invalid_argument("'" + a.text + "' names nothing after the ':'");
  if (scheme == "exec") {
    a.kind = Kind::exec;
    a.command = std::string(rest);
    return a;
  }
  if (scheme == "serial") {
    a.kind = Kind::serial;
    const auto comma = rest.find(',');
    a.device = std::string(rest.substr(0, comma));
    if (a.device.empty()) throw std::invalid_argument("'" + a.text + "' has no device");
    if (comma != std::string_view::npos) {
      const std::string_view option = rest.substr(comma + 1);
      if (option.substr(0, 5) != "baud=" || !all_digits(option.substr(5))) {
        throw std::invalid_argument("'" + a.text + "': the only option is baud=N");
      }
      a.baud = std::stoi(std::string(option.substr(5)));
    }
    if (!supported_baud(a.baud)) {
      throw std::invalid_argument("'" + a.text + "': baud must be 9600, 19200, 38400, 57600, "
                                  "115200, 230400, 460800 or 921600");
    }
    return a;
  }
  a.kind = Kind::tcp;
  const auto port_colon = rest.rfind(':');
  if (port_colon == std::string_view::npos) {
    throw std::invalid_argument("'" + a.text + "' needs tcp:HOST:PORT");
  }
  std::string_view host = rest.substr(0, port_colon);
  const std::string_view port = rest.substr(port_colon + 1);
  if (host.size() >= 2 && host.front() == '[' && host.back() == ']') {
    host = host.substr(1, host.size() - 2);
  }
  if (host.empty()) throw std::invalid_argument("'" + a.text + "' has no host");
  if (!all_digits(port) || std::stoi(std::string(port)) < 1 || std::stoi(std::string(port)) > 65535) {
    throw std::invalid_argument("'" + a.text + "': the port must be in [1, 65535]");
  }
  a.host = std::string(host);
  a.port = std::stoi(std::string(port));
  return a;
}

std::string_view RobotAddress::transport() const {
  switch (kind) {
    case Kind::exec: return "exec";
    case Kind::serial: return "serial";
    case Kind::tcp: return "tcp";
  }
  return "exec";
}

ProtocolRobot::ProtocolRobot(RobotAddress address, ProtocolRobotOptions options)
    : address_(std::move(address)),
      options_(std::move(options)),
      interrupter_(std::make_unique<Interrupter>()) {
  using std::chrono::milliseconds;
  if (options_.answer_timeout < milliseconds(1) || options_.answer_timeout > milliseconds(60000)) {
    throw std::invalid_argument("the robot's answer timeout must be in [1, 60000] ms");
  }
  if (options_.hello_timeout < milliseconds(1) || options_.hello_timeout > milliseconds(600000)) {
    throw std::invalid_argument("the robot's hello timeout must be in [1, 600000] ms");
  }
  if (!(options_.sensor_tolerance >= 0.0 && options_.sensor_tolerance <= 1.0)) {
    throw std::invalid_argument("the sensor tolerance must be in [0, 1], got " +
                                std::to_string(options_.sensor_tolerance));
  }
  connect();
  spec_ = spec_of(hello_, address_.transport());
}

ProtocolRobot::~ProtocolRobot() {
  stop();
  if (link_) link_->close();
}

void ProtocolRobot::connect() {
  answer_pending_ = false;
  link_ = open_robot_link(address_, options_.hello_timeout, options_.log, interrupter_.get());
  const auto deadline = Clock::now() + options_.hello_timeout;
  try {
    std::string line;
    try {
      line = link_->read_line(deadline);
    } catch (const RobotTimeout&) {
      throw RobotFault("no hello within " + ms(options_.hello_timeout));
    }
    protocol::Hello hello = protocol::parse_hello(line);
    try {
      line = link_->read_line(deadline);
    } catch (const RobotTimeout&) {
      throw RobotFault("no first sense line within " + ms(options_.hello_timeout) +
                       " of connecting");
    }
    const protocol::Sense first = protocol::parse_sense(line, hello, options_.sensor_tolerance);
    clamped_ += first.clamped;
    hello_ = std::move(hello);
    raw_ = first.values;
    reward_.reset();  // a reward before any action rewards nothing
  } catch (const RobotInterrupted&) {
    link_->close();  // interrupted too: kills an exec: program at once
    link_.reset();
    throw;
  } catch (const std::exception& e) {
    link_->close();
    link_.reset();
    throw RobotFault(address_.text + ": " + e.what());
  }
  normalise_readings();
}

void ProtocolRobot::normalise_readings() {
  normalised_.resize(raw_.size());
  for (std::size_t i = 0; i < raw_.size(); ++i) {
    normalised_[i] = protocol::normalise(raw_[i], hello_.sensors[i]);
  }
}

void ProtocolRobot::reconnect() {
  if (link_) link_->close();
  link_.reset();
  const std::vector<double> min = spec_.action_min, max = spec_.action_max;
  const std::size_t sensors = spec_.sensor_dims;
  connect();
  RobotSpec fresh = spec_of(hello_, address_.transport());
  if (fresh.sensor_dims != sensors || fresh.action_min != min || fresh.action_max != max) {
    link_->close();
    link_.reset();
    throw RobotFault(address_.text + ": the robot came back as a different robot (" +
                     std::to_string(fresh.sensor_dims) + " sensors, " +
                     std::to_string(fresh.action_min.size()) + " actuators, or another range)");
  }
  spec_ = std::move(fresh);
}

void ProtocolRobot::interrupt() noexcept { interrupter_->raise(); }

void ProtocolRobot::clear_interrupt() noexcept { interrupter_->clear(); }

void ProtocolRobot::drop_late_answer() {
  try {
    link_->read_line(Clock::now() + options_.answer_timeout);
  } catch (const RobotTimeout&) {
    fault("no answer within " + ms(options_.answer_timeout) + " to an act a STOP cut short");
  } catch (const RobotFault& e) {
    fault(e.what());
  }
  answer_pending_ = false;
}

std::vector<double> ProtocolRobot::sense() {
  if (!link_) throw RobotFault(address_.text + ": the robot is not connected");
  return normalised_;
}

void ProtocolRobot::fault(const std::string& what) {
  if (link_) {
    // The robot may still listen: tell it to stop before letting it go.
    try {
      link_->write_line(protocol::stop_line(), Clock::now() + kStopTimeout);
    } catch (const std::exception&) {
    }
    link_->close();
    link_.reset();
  }
  throw RobotFault(what);
}

void ProtocolRobot::act(std::span<const double> action) {
  if (!link_) throw RobotFault(address_.text + ": the robot is not connected");
  if (action.size() != hello_.actuators.size()) {
    throw std::invalid_argument("act: expected " + std::to_string(hello_.actuators.size()) +
                                " values, got " + std::to_string(action.size()));
  }
  const std::string request = protocol::act_line(action);
  std::string answer;
  if (interrupter_->raised()) throw RobotInterrupted("interrupted by STOP");
  if (answer_pending_) drop_late_answer();
  try {
    // Anything waiting now was not asked for: a robot that floods, or one that went away.
    if (link_->has_unread()) {
      std::string extra;
      try {
        extra = link_->read_line(Clock::now());
      } catch (const RobotTimeout&) {
        extra = "(part of a line)";
      }
      fault("the robot sent a line Fido did not ask for: " + protocol::quote(extra));
    }
    link_->write_line(request, Clock::now() + options_.answer_timeout);
    try {
      answer = link_->read_line(Clock::now() + options_.answer_timeout);
    } catch (const RobotInterrupted&) {
      answer_pending_ = true;
      throw;
    }
  } catch (const RobotTimeout&) {
    fault("no answer within " + ms(options_.answer_timeout) + " to " + request);
  } catch (const RobotFault& e) {
    fault(e.what());
  }
  protocol::Sense sense;
  try {
    sense = protocol::parse_sense(answer, hello_, options_.sensor_tolerance);
  } catch (const protocol::ProtocolError& e) {
    fault(e.what());
  }
  clamped_ += sense.clamped;
  raw_ = std::move(sense.values);
  normalise_readings();
  reward_ = sense.reward;
}

void ProtocolRobot::stop() noexcept {
  if (!link_) return;
  try {
    link_->write_line(protocol::stop_line(), Clock::now() + kStopTimeout);
  } catch (const std::exception&) {
    // The next act() finds out what is wrong with the link; stop() must not throw.
  }
}

std::optional<double> ProtocolRobot::take_reward() { return std::exchange(reward_, std::nullopt); }

}  // namespace fido::serve
