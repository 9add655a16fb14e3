// The robot protocol's messages (docs/robot-protocol.md, version 1): parsing what a robot sends
// (its hello and its sense lines) and writing what Fido sends (act and stop). Pure functions on
// strings, without I/O, so that every transport shares them and the fuzz target
// (fuzz/robot_line_fuzz.cpp) can call them on arbitrary bytes.
#pragma once

#include <cstddef>
#include <optional>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace fido::serve::protocol {

inline constexpr int kVersion = 1;
// A line's limit, the newline not counted: a longer one is a protocol error.
inline constexpr std::size_t kMaxLineBytes = 64 * 1024;
inline constexpr std::size_t kMaxNameBytes = 64;
inline constexpr std::size_t kMaxSensors = 64;
inline constexpr std::size_t kMaxActuators = 16;
inline constexpr long kMaxWatchdogMs = 3'600'000;

// A line the robot sent that breaks the protocol. The message says what was wrong, and quotes the
// line cut to 120 bytes.
class ProtocolError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct Sensor {
  std::string name;
  double min = -1.0, max = 1.0;
};

struct Actuator {
  std::string name;
  double min = -1.0, max = 1.0;
  double stop = 0.0;  // the output when stopped; may lie outside [min, max]
};

struct Hello {
  std::string name;
  std::vector<Sensor> sensors;
  std::vector<Actuator> actuators;
  std::optional<long> watchdog_ms;
};

struct Sense {
  std::vector<double> values;   // as the robot sent them, clamped into the sensors' ranges
  std::optional<double> reward;  // in [-1, 1]
  std::size_t clamped = 0;       // values that lay outside their range, within the tolerance
};

// The robot's first line. Throws ProtocolError for anything docs/robot-protocol.md does not allow
// (not a JSON object, another version, a missing or wrong field, an empty or over-long name, too
// many sensors or actuators, a non-finite or empty range).
Hello parse_hello(std::string_view line);
// A sense line for the robot `hello` describes. A value at most `tolerance` times its sensor's
// range (max - min) outside that range is clamped into it and counted in Sense::clamped. Throws
// ProtocolError for a line without "sense", the wrong number of values, a value that is not a
// finite number or lies farther outside its range, or a reward that is not a number in [-1, 1];
// std::invalid_argument for a tolerance outside [0, 1].
Sense parse_sense(std::string_view line, const Hello& hello, double tolerance = 0.0);

// {"act":[...]}: shortest round-trip decimal numbers.
std::string act_line(std::span<const double> action);
// {"stop":true}
std::string stop_line();

// A sensor reading mapped from [min, max] to [-1, 1], as the learner sees it.
double normalise(double value, const Sensor& sensor);
// `line` cut to 120 bytes (with "..." when cut) and its control bytes escaped, for messages.
std::string quote(std::string_view line);

}  // namespace fido::serve::protocol
