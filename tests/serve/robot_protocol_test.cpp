#include "fido/serve/robot_protocol.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "fido/serve/protocol_robot.h"

namespace fido::serve::protocol {
namespace {

const char* const kHello =
    R"({"fido":1,"name":"pi-tank","watchdog_ms":1000,)"
    R"("sensors":[{"name":"line","min":-1,"max":1},{"name":"light","min":0,"max":1023}],)"
    R"("actuators":[{"name":"left","min":-1,"max":1,"stop":0},{"name":"grip","min":0,"max":1,"stop":2}]})";

// The message of the ProtocolError `line` raises, or "" when it parses.
std::string hello_error(const std::string& line) {
  try {
    parse_hello(line);
  } catch (const ProtocolError& e) {
    return e.what();
  }
  return "";
}

std::string sense_error(const std::string& line) {
  const Hello hello = parse_hello(kHello);
  try {
    parse_sense(line, hello);
  } catch (const ProtocolError& e) {
    return e.what();
  }
  return "";
}

bool contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

TEST(RobotProtocol, AHelloDescribesTheRobot) {
  const Hello h = parse_hello(kHello);
  EXPECT_EQ(h.name, "pi-tank");
  ASSERT_EQ(h.sensors.size(), 2u);
  EXPECT_EQ(h.sensors[1].name, "light");
  EXPECT_EQ(h.sensors[1].max, 1023.0);
  ASSERT_EQ(h.actuators.size(), 2u);
  EXPECT_EQ(h.actuators[1].stop, 2.0);  // a stop outside the range is allowed
  EXPECT_EQ(h.watchdog_ms, 1000);
}

TEST(RobotProtocol, UnknownFieldsAreIgnoredAndStopDefaultsToZeroInRange) {
  const Hello h = parse_hello(
      R"({"fido":1,"name":"x","colour":"red","sensors":[{"name":"s","min":0,"max":1,"unit":"lux"}],)"
      R"("actuators":[{"name":"a","min":0.5,"max":1},{"name":"b","min":-1,"max":1}]})");
  EXPECT_FALSE(h.watchdog_ms.has_value());
  EXPECT_EQ(h.actuators[0].stop, 0.5);  // 0 clamped into [0.5, 1]
  EXPECT_EQ(h.actuators[1].stop, 0.0);
}

TEST(RobotProtocol, BadHellosAreRefusedSayingWhy) {
  EXPECT_TRUE(contains(hello_error("not json"), "not JSON"));
  EXPECT_TRUE(contains(hello_error("[1,2]"), "not a JSON object"));
  EXPECT_TRUE(contains(hello_error(R"({"name":"x"})"), "no \"fido\" version"));
  EXPECT_TRUE(contains(hello_error(R"({"fido":2,"name":"x","sensors":[],"actuators":[]})"),
                       "unsupported protocol version 2"));
  EXPECT_TRUE(contains(hello_error(R"({"fido":"1"})"), "unsupported protocol version"));
  const std::string body =
      R"("sensors":[{"name":"s","min":0,"max":1}],"actuators":[{"name":"a","min":-1,"max":1}])";
  EXPECT_EQ(hello_error(R"({"fido":1,"name":"x",)" + body + "}"), "");
  EXPECT_TRUE(contains(hello_error(R"({"fido":1,)" + body + "}"), "no \"name\""));
  EXPECT_TRUE(contains(hello_error(R"({"fido":1,"name":"",)" + body + "}"), "1 to 64 bytes"));
  EXPECT_TRUE(contains(hello_error(R"({"fido":1,"name":")" + std::string(65, 'n') + "\"," + body + "}"),
                       "1 to 64 bytes"));
  EXPECT_TRUE(contains(
      hello_error(R"({"fido":1,"name":"x","sensors":[],"actuators":[{"name":"a","min":-1,"max":1}]})"),
      "1 to 64 sensors"));
  EXPECT_TRUE(contains(hello_error(R"({"fido":1,"name":"x","actuators":[]})"), "\"sensors\" array"));
  EXPECT_TRUE(contains(
      hello_error(R"({"fido":1,"name":"x","sensors":[{"name":"s","min":1,"max":1}],"actuators":[{"name":"a","min":-1,"max":1}]})"),
      "min < max"));
  // JSON cannot say infinity; an overflowing number is refused as it parses.
  EXPECT_TRUE(contains(
      hello_error(R"({"fido":1,"name":"x","sensors":[{"name":"s","min":0,"max":1e999}],"actuators":[{"name":"a","min":-1,"max":1}]})"),
      "not JSON"));
  EXPECT_TRUE(contains(
      hello_error(R"({"fido":1,"name":"x","sensors":[{"name":"s","min":"0","max":1}],"actuators":[{"name":"a","min":-1,"max":1}]})"),
      "min is not a number"));
  EXPECT_TRUE(contains(hello_error(R"({"fido":1,"name":"x",)" + body + R"(,"watchdog_ms":0})"),
                       "watchdog_ms"));
  EXPECT_TRUE(contains(hello_error(R"({"fido":1,"name":"x",)" + body + R"(,"watchdog_ms":2.5})"),
                       "watchdog_ms"));
  std::string many = R"({"fido":1,"name":"x","sensors":[{"name":"s","min":0,"max":1}],"actuators":[)";
  for (int i = 0; i < 17; ++i) many += std::string(i ? "," : "") + R"({"name":"a","min":-1,"max":1})";
  EXPECT_TRUE(contains(hello_error(many + "]}"), "1 to 16 actuators"));
}

TEST(RobotProtocol, ASenseLineCarriesOneValuePerSensorAndMaybeAReward) {
  const Hello hello = parse_hello(kHello);
  const Sense s = parse_sense(R"({"sense":[-0.5,512],"extra":true})", hello);
  EXPECT_EQ(s.values, (std::vector<double>{-0.5, 512.0}));
  EXPECT_FALSE(s.reward.has_value());
  EXPECT_EQ(parse_sense(R"({"sense":[1,0],"reward":-1})", hello).reward, -1.0);
}

TEST(RobotProtocol, AReadingWithinTheToleranceIsClampedAndCounted) {
  const Hello hello = parse_hello(kHello);
  // 2 % of line's range [-1, 1] is 0.04; of light's [0, 1023], 20.46.
  const Sense s = parse_sense(R"({"sense":[1.03,-20]})", hello, 0.02);
  EXPECT_EQ(s.values, (std::vector<double>{1.0, 0.0}));
  EXPECT_EQ(s.clamped, 2u);
  const Sense inside = parse_sense(R"({"sense":[1,1023]})", hello, 0.02);
  EXPECT_EQ(inside.clamped, 0u);
}

TEST(RobotProtocol, AReadingBeyondTheToleranceIsAFault) {
  const Hello hello = parse_hello(kHello);
  try {
    parse_sense(R"({"sense":[1.05,0]})", hello, 0.02);
    FAIL() << "1.05 is 0.05 outside [-1, 1], more than 0.04";
  } catch (const ProtocolError& e) {
    EXPECT_TRUE(contains(e.what(), "sensor line is outside its range [-1.0, 1.0] by more than"));
  }
  EXPECT_THROW(parse_sense(R"({"sense":[0,-21]})", hello, 0.02), ProtocolError);
}

TEST(RobotProtocol, ZeroToleranceRefusesAnyReadingOutsideItsRange) {
  const Hello hello = parse_hello(kHello);
  EXPECT_THROW(parse_sense(R"({"sense":[1.000001,0]})", hello, 0.0), ProtocolError);
  EXPECT_THROW(parse_sense(R"({"sense":[1.000001,0]})", hello), ProtocolError);  // the default
  EXPECT_EQ(parse_sense(R"({"sense":[1,0]})", hello, 0.0).clamped, 0u);
}

TEST(RobotProtocol, ABadToleranceIsRefused) {
  const Hello hello = parse_hello(kHello);
  for (double bad : {-0.01, 1.5, std::numeric_limits<double>::quiet_NaN()}) {
    EXPECT_THROW(parse_sense(R"({"sense":[0,0]})", hello, bad), std::invalid_argument) << bad;
  }
  ProtocolRobotOptions options;
  options.sensor_tolerance = 2.0;
  EXPECT_THROW(ProtocolRobot(RobotAddress::parse("exec:true"), options), std::invalid_argument);
}

TEST(RobotProtocol, BadSenseLinesAreRefusedSayingWhy) {
  EXPECT_TRUE(contains(sense_error("garbage!"), "not JSON"));
  EXPECT_TRUE(contains(sense_error(R"({"sense":[0.1,2,3]})"), "expected 2 sense values, got 3"));
  EXPECT_TRUE(contains(sense_error(R"({"sense":[NaN,2]})"), "not JSON"));  // JSON has no NaN
  EXPECT_TRUE(contains(sense_error(R"({"sense":[1e999,2]})"), "not JSON"));
  EXPECT_TRUE(contains(sense_error(R"({"sense":[5.0,2]})"), "sensor line is outside its range [-1.0, 1.0]"));
  EXPECT_TRUE(contains(sense_error(R"({"sense":[0,-1]})"), "sensor light is outside"));
  EXPECT_TRUE(contains(sense_error(R"({"sense":["0",2]})"), "not a number"));
  EXPECT_TRUE(contains(sense_error(R"({"act":[0,2]})"), "expected a \"sense\" array"));
  EXPECT_TRUE(contains(sense_error(R"({"sense":[0,2],"reward":1.5})"), "reward must be"));
  EXPECT_TRUE(contains(sense_error(R"({"sense":[0,2],"reward":"yes"})"), "reward must be"));
  EXPECT_TRUE(contains(sense_error(std::string(kMaxLineBytes + 1, ' ')), "longer than 65536"));
}

TEST(RobotProtocol, ErrorsQuoteTheLineCutAndEscaped) {
  const std::string message = sense_error("\x01" + std::string(300, 'x'));
  EXPECT_TRUE(contains(message, "'\\x01xxx")) << message;
  EXPECT_TRUE(contains(message, "'...")) << message;
  EXPECT_LT(message.size(), 200u);
}

TEST(RobotProtocol, FidosLinesRoundTripEveryDouble) {
  const std::vector<double> action{0.1, -1.0, 1.0 / 3.0, 5e-324, 0.0};
  const std::string line = act_line(action);
  EXPECT_EQ(line.rfind("{\"act\":[", 0), 0u);
  // The robot side reads it with any JSON parser: a sense line of the same numbers parses back.
  Hello hello;
  for (std::size_t i = 0; i < action.size(); ++i) hello.sensors.push_back({"s", -1.0, 1.0});
  const Sense back = parse_sense("{\"sense\":" + line.substr(7, line.size() - 8) + "}", hello);
  EXPECT_EQ(back.values, action);
  EXPECT_EQ(stop_line(), "{\"stop\":true}");
}

TEST(RobotProtocol, SensorsAreNormalisedFromTheirRangeToPlusMinusOne) {
  const Sensor light{"light", 0.0, 1000.0};
  EXPECT_DOUBLE_EQ(normalise(0.0, light), -1.0);
  EXPECT_DOUBLE_EQ(normalise(500.0, light), 0.0);
  EXPECT_DOUBLE_EQ(normalise(1000.0, light), 1.0);
}

TEST(RobotAddress, ParsesEveryTransport) {
  const RobotAddress e = RobotAddress::parse("exec:python3 robot.py --seed 1");
  EXPECT_EQ(e.kind, RobotAddress::Kind::exec);
  EXPECT_EQ(e.command, "python3 robot.py --seed 1");
  const RobotAddress s = RobotAddress::parse("serial:/dev/ttyACM0");
  EXPECT_EQ(s.device, "/dev/ttyACM0");
  EXPECT_EQ(s.baud, 115200);
  EXPECT_EQ(RobotAddress::parse("serial:/dev/ttyUSB1,baud=9600").baud, 9600);
  const RobotAddress t = RobotAddress::parse("tcp:robot.local:5000");
  EXPECT_EQ(t.host, "robot.local");
  EXPECT_EQ(t.port, 5000);
  EXPECT_EQ(RobotAddress::parse("tcp:[::1]:7").host, "::1");
  EXPECT_EQ(t.transport(), "tcp");
}

TEST(RobotAddress, RefusesWhatItCannotUse) {
  for (const char* bad : {"", "sim2", "ftp:x", "exec:", "serial:", "serial:,baud=9600",
                          "serial:/dev/x,baud=12345", "serial:/dev/x,parity=even",
                          "serial:/dev/x,baud=", "tcp:host", "tcp::80", "tcp:host:0",
                          "tcp:host:65536", "tcp:host:http"}) {
    EXPECT_THROW(RobotAddress::parse(bad), std::invalid_argument) << bad;
  }
}

}  // namespace
}  // namespace fido::serve::protocol
