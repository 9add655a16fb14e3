#include "fido/serve/robot_protocol.h"

#include <algorithm>
#include <charconv>
#include <cmath>

#include <nlohmann/json.hpp>

namespace fido::serve::protocol {
namespace {

using nlohmann::json;

constexpr std::size_t kQuoteBytes = 120;

[[noreturn]] void fail(const std::string& what, std::string_view line) {
  throw ProtocolError(what + ": " + quote(line));
}

json parse_object(std::string_view line, const char* what) {
  if (line.size() > kMaxLineBytes) {
    fail(std::string(what) + " is longer than " + std::to_string(kMaxLineBytes) + " bytes", line);
  }
  json doc = json::parse(line.begin(), line.end(), nullptr, /*allow_exceptions=*/false);
  if (doc.is_discarded()) fail(std::string(what) + " is not JSON", line);
  if (!doc.is_object()) fail(std::string(what) + " is not a JSON object", line);
  return doc;
}

double finite_number(const json& object, const char* key, const std::string& where,
                     std::string_view line) {
  const auto it = object.find(key);
  if (it == object.end()) fail(where + " has no \"" + key + "\"", line);
  if (!it->is_number()) fail(where + "." + key + " is not a number", line);
  const double value = it->get<double>();
  if (!std::isfinite(value)) fail(where + "." + key + " is not finite", line);
  return value;
}

std::string name_of(const json& object, const std::string& where, std::string_view line) {
  const auto it = object.find("name");
  if (it == object.end() || !it->is_string()) fail(where + " has no \"name\" string", line);
  std::string name = it->get<std::string>();
  if (name.empty() || name.size() > kMaxNameBytes) {
    fail(where + ".name must have 1 to " + std::to_string(kMaxNameBytes) + " bytes", line);
  }
  return name;
}

const json& array_field(const json& doc, const char* key, std::size_t most,
                        std::string_view line) {
  const auto it = doc.find(key);
  if (it == doc.end() || !it->is_array()) {
    fail(std::string("the hello has no \"") + key + "\" array", line);
  }
  if (it->empty() || it->size() > most) {
    fail(std::string("the hello must declare 1 to ") + std::to_string(most) + " " + key, line);
  }
  return *it;
}

void read_range(const json& item, const std::string& where, std::string_view line, double& min,
                double& max) {
  min = finite_number(item, "min", where, line);
  max = finite_number(item, "max", where, line);
  if (!(min < max)) fail(where + " needs min < max", line);
}

}  // namespace

std::string quote(std::string_view line) {
  static const char* const kHex = "0123456789abcdef";
  std::string out = "'";
  for (std::size_t i = 0; i < line.size() && i < kQuoteBytes; ++i) {
    const auto c = static_cast<unsigned char>(line[i]);
    if (c < 0x20 || c == 0x7f) {
      out += "\\x";
      out += kHex[c >> 4];
      out += kHex[c & 15];
    } else {
      out += static_cast<char>(c);
    }
  }
  out += line.size() > kQuoteBytes ? "'..." : "'";
  return out;
}

Hello parse_hello(std::string_view line) {
  const json doc = parse_object(line, "the hello");
  const auto version = doc.find("fido");
  if (version == doc.end()) fail("the hello has no \"fido\" version", line);
  if (!version->is_number_integer() || version->get<long long>() != kVersion) {
    fail("unsupported protocol version " + version->dump() + " (this Fido speaks " +
             std::to_string(kVersion) + ")",
         line);
  }
  Hello hello;
  hello.name = name_of(doc, "the hello", line);
  const json& sensors = array_field(doc, "sensors", kMaxSensors, line);
  for (std::size_t i = 0; i < sensors.size(); ++i) {
    const std::string where = "sensors[" + std::to_string(i) + "]";
    if (!sensors[i].is_object()) fail(where + " is not an object", line);
    Sensor s;
    s.name = name_of(sensors[i], where, line);
    read_range(sensors[i], where, line, s.min, s.max);
    hello.sensors.push_back(std::move(s));
  }
  const json& actuators = array_field(doc, "actuators", kMaxActuators, line);
  for (std::size_t i = 0; i < actuators.size(); ++i) {
    const std::string where = "actuators[" + std::to_string(i) + "]";
    if (!actuators[i].is_object()) fail(where + " is not an object", line);
    Actuator a;
    a.name = name_of(actuators[i], where, line);
    read_range(actuators[i], where, line, a.min, a.max);
    a.stop = actuators[i].contains("stop") ? finite_number(actuators[i], "stop", where, line)
                                           : std::fmin(std::fmax(0.0, a.min), a.max);
    hello.actuators.push_back(std::move(a));
  }
  if (const auto w = doc.find("watchdog_ms"); w != doc.end()) {
    if (!w->is_number_integer() || w->get<long long>() < 1 ||
        w->get<long long>() > kMaxWatchdogMs) {
      fail("watchdog_ms must be an integer in [1, " + std::to_string(kMaxWatchdogMs) + "]", line);
    }
    hello.watchdog_ms = static_cast<long>(w->get<long long>());
  }
  return hello;
}

Sense parse_sense(std::string_view line, const Hello& hello, double tolerance) {
  if (!(tolerance >= 0.0 && tolerance <= 1.0)) {
    throw std::invalid_argument("the sensor tolerance must be in [0, 1], got " +
                                std::to_string(tolerance));
  }
  const json doc = parse_object(line, "the sense line");
  const auto values = doc.find("sense");
  if (values == doc.end() || !values->is_array()) fail("expected a \"sense\" array", line);
  if (values->size() != hello.sensors.size()) {
    fail("expected " + std::to_string(hello.sensors.size()) + " sense values, got " +
             std::to_string(values->size()),
         line);
  }
  Sense sense;
  sense.values.reserve(values->size());
  for (std::size_t i = 0; i < values->size(); ++i) {
    const Sensor& s = hello.sensors[i];
    const json& v = (*values)[i];
    if (!v.is_number()) fail("sensor " + s.name + " is not a number", line);
    const double x = v.get<double>();
    if (!std::isfinite(x)) fail("sensor " + s.name + " is not finite", line);
    const double slack = tolerance * (s.max - s.min);
    if (x < s.min - slack || x > s.max + slack) {
      fail("sensor " + s.name + " is outside its range [" + json(s.min).dump() + ", " +
               json(s.max).dump() + "]" +
               (slack > 0.0 ? " by more than the tolerance " + json(slack).dump() : ""),
           line);
    }
    if (x < s.min || x > s.max) ++sense.clamped;
    sense.values.push_back(std::clamp(x, s.min, s.max));
  }
  if (const auto r = doc.find("reward"); r != doc.end()) {
    const double x = r->is_number() ? r->get<double>() : NAN;
    if (!(x >= -1.0 && x <= 1.0)) fail("reward must be a number in [-1, 1]", line);
    sense.reward = x;
  }
  return sense;
}

std::string act_line(std::span<const double> action) {
  std::string line = "{\"act\":[";
  char number[32];
  for (std::size_t i = 0; i < action.size(); ++i) {
    if (i > 0) line += ',';
    const auto end = std::to_chars(number, number + sizeof number, action[i]).ptr;
    line.append(number, end);
  }
  line += "]}";
  return line;
}

std::string stop_line() { return "{\"stop\":true}"; }

double normalise(double value, const Sensor& sensor) {
  return 2.0 * (value - sensor.min) / (sensor.max - sensor.min) - 1.0;
}

}  // namespace fido::serve::protocol
