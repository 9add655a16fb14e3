// The robot protocol's parser (include/fido/serve/robot_protocol.h) on any bytes: what a robot,
// broken or hostile, may send Fido. The input's first line is read as a hello; every further line
// as a sense line for that hello (or, when the hello is refused, for a fixed two-sensor robot).
//
// Properties, for every input:
//   - nothing but protocol::ProtocolError comes out of parse_hello() and parse_sense();
//   - a hello that parses holds what docs/robot-protocol.md allows: 1-64 sensors and 1-16
//     actuators, names of 1-64 bytes, finite ranges with min < max, a stop that is finite;
//   - a sense that parses has one finite value per sensor inside its range, whose normalised
//     value is in [-1, 1], and a reward, if any, in [-1, 1];
//   - Fido's act line for those values reads back the same numbers;
//   - an error's quoted line is cut (a message stays short whatever the line).
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

#include "fido/serve/robot_protocol.h"
#include "fuzz_target.h"

namespace fido::fuzz {
namespace {

namespace protocol = serve::protocol;

constexpr std::size_t kMaxMessageBytes = 1024;

protocol::Hello fixed_robot() {
  protocol::Hello h;
  h.name = "fixed";
  h.sensors = {{"a", -1.0, 1.0}, {"b", 0.0, 1023.0}};
  h.actuators = {{"l", -1.0, 1.0, 0.0}};
  return h;
}

void check_hello(const protocol::Hello& h) {
  FIDO_FUZZ_CHECK(!h.name.empty() && h.name.size() <= protocol::kMaxNameBytes);
  FIDO_FUZZ_CHECK(!h.sensors.empty() && h.sensors.size() <= protocol::kMaxSensors);
  FIDO_FUZZ_CHECK(!h.actuators.empty() && h.actuators.size() <= protocol::kMaxActuators);
  for (const protocol::Sensor& s : h.sensors) {
    FIDO_FUZZ_CHECK(!s.name.empty() && s.name.size() <= protocol::kMaxNameBytes);
    FIDO_FUZZ_CHECK(std::isfinite(s.min) && std::isfinite(s.max) && s.min < s.max);
  }
  for (const protocol::Actuator& a : h.actuators) {
    FIDO_FUZZ_CHECK(!a.name.empty() && a.name.size() <= protocol::kMaxNameBytes);
    FIDO_FUZZ_CHECK(std::isfinite(a.min) && std::isfinite(a.max) && a.min < a.max);
    FIDO_FUZZ_CHECK(std::isfinite(a.stop));
  }
  if (h.watchdog_ms) {
    FIDO_FUZZ_CHECK(*h.watchdog_ms >= 1 && *h.watchdog_ms <= protocol::kMaxWatchdogMs);
  }
}

void check_sense(std::string_view line, const protocol::Hello& hello) {
  protocol::Sense s;
  try {
    s = protocol::parse_sense(line, hello);
  } catch (const protocol::ProtocolError& e) {
    FIDO_FUZZ_CHECK(std::string_view(e.what()).size() <= kMaxMessageBytes);
    return;
  }
  FIDO_FUZZ_CHECK(s.values.size() == hello.sensors.size());
  for (std::size_t i = 0; i < s.values.size(); ++i) {
    const double v = s.values[i];
    FIDO_FUZZ_CHECK(std::isfinite(v) && v >= hello.sensors[i].min && v <= hello.sensors[i].max);
    const double n = protocol::normalise(v, hello.sensors[i]);
    FIDO_FUZZ_CHECK(n >= -1.0 - 1e-12 && n <= 1.0 + 1e-12);
  }
  if (s.reward) FIDO_FUZZ_CHECK(*s.reward >= -1.0 && *s.reward <= 1.0);
  // The same numbers, sent back as Fido sends actions, read back exactly.
  const std::string act = protocol::act_line(s.values);
  const std::string echoed = "{\"sense\":" + act.substr(7, act.size() - 8) + "}";
  FIDO_FUZZ_CHECK(protocol::parse_sense(echoed, hello).values == s.values);
}

}  // namespace
}  // namespace fido::fuzz

FIDO_FUZZ_TARGET(robot_line) {
  namespace protocol = fido::serve::protocol;
  const std::string_view input(reinterpret_cast<const char*>(data), size);
  const std::size_t first_end = input.find('\n');
  const std::string_view first = input.substr(0, first_end);
  protocol::Hello hello = fido::fuzz::fixed_robot();
  try {
    hello = protocol::parse_hello(first);
    fido::fuzz::check_hello(hello);
  } catch (const protocol::ProtocolError& e) {
    FIDO_FUZZ_CHECK(std::string_view(e.what()).size() <= fido::fuzz::kMaxMessageBytes);
    fido::fuzz::check_sense(first, hello);
  }
  std::string_view rest = first_end == std::string_view::npos ? "" : input.substr(first_end + 1);
  while (!rest.empty()) {
    const std::size_t end = rest.find('\n');
    fido::fuzz::check_sense(rest.substr(0, end), hello);
    rest = end == std::string_view::npos ? "" : rest.substr(end + 1);
  }
  return 0;
}
