// ProtocolRobot over each transport (a program's pipes, a TCP socket, a pty standing in for a
// serial port) against tests/robots/bad_robot.py: a good robot works, and every way of breaking
// the protocol is a RobotFault with a clear message, within the answer timeout, with stop sent
// when the link still works, and a reconnect afterwards.
#include "fido/serve/protocol_robot.h"

#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "support/temp_dir.h"

namespace fido::serve {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;
using std::chrono::milliseconds;

const std::string kBadRobot = std::string(FIDO_SOURCE_DIR) + "/tests/robots/bad_robot.py";
constexpr milliseconds kAnswerTimeout{300};

enum class Transport { exec, tcp, pty };

std::string name_of(Transport t) {
  switch (t) {
    case Transport::exec: return "exec";
    case Transport::tcp: return "tcp";
    case Transport::pty: return "pty";
  }
  return "";
}

// A robot script serving a TCP port or a pty (bad_robot.py by default), as a child process;
// killed at the end.
class RobotServer {
 public:
  explicit RobotServer(const std::vector<std::string>& args, const std::string& script = kBadRobot) {
    int out[2];
    if (pipe(out) != 0) throw std::runtime_error("pipe");
    std::vector<std::string> text = {"python3", script};
    text.insert(text.end(), args.begin(), args.end());
    std::vector<char*> argv;
    for (std::string& a : text) argv.push_back(a.data());
    argv.push_back(nullptr);
    pid_ = fork();
    if (pid_ == 0) {
      dup2(out[1], 1);
      close(out[0]);
      close(out[1]);
      execvp("python3", argv.data());
      _exit(127);
    }
    close(out[1]);
    // Its first line: "PORT <n>" or "PTY <path>".
    std::string line;
    char c = 0;
    while (read(out[0], &c, 1) == 1 && c != '\n') line += c;
    close(out[0]);
    where_ = line.substr(line.find(' ') + 1);
  }
  ~RobotServer() { kill_now(); }
  const std::string& where() const { return where_; }
  void kill_now() {
    if (pid_ <= 0) return;
    kill(pid_, SIGKILL);
    int status = 0;
    waitpid(pid_, &status, 0);
    pid_ = -1;
  }

 private:
  pid_t pid_ = -1;
  std::string where_;
};

struct Case {
  Transport transport;
  std::unique_ptr<RobotServer> server;
  RobotAddress address;
};

class ProtocolRobotTest : public ::testing::TestWithParam<Transport> {
 protected:
  // A robot of `mode` (bad_robot.py's --mode) over this test's transport, logging to log_.
  RobotAddress robot(const std::string& mode, std::vector<std::string> extra = {}) {
    std::vector<std::string> args = {"--mode", mode, "--log", log_.string()};
    args.insert(args.end(), extra.begin(), extra.end());
    switch (GetParam()) {
      case Transport::exec: {
        std::string command = "exec python3 " + kBadRobot;
        for (const std::string& a : args) command += " '" + a + "'";
        return RobotAddress::parse("exec:" + command);
      }
      case Transport::tcp:
        args.insert(args.end(), {"--tcp-listen", "0", "--idle-exit", "20"});
        server_ = std::make_unique<RobotServer>(args);
        return RobotAddress::parse("tcp:127.0.0.1:" + server_->where());
      case Transport::pty:
        args.insert(args.end(), {"--pty", "--idle-exit", "20"});
        server_ = std::make_unique<RobotServer>(args);
        return RobotAddress::parse("serial:" + server_->where());
    }
    throw std::logic_error("transport");
  }

  static ProtocolRobotOptions options() {
    ProtocolRobotOptions o;
    o.answer_timeout = kAnswerTimeout;
    o.hello_timeout = milliseconds(10000);
    o.log = [](std::string_view) {};
    return o;
  }

  // The events bad_robot.py logged of `kind` ("stop", "act", "hello", "close").
  std::size_t logged(const std::string& kind) const {
    std::ifstream in(log_);
    std::string line;
    std::size_t n = 0;
    while (std::getline(in, line)) n += line.find("\"" + kind + "\"") != std::string::npos;
    return n;
  }
  // Waits up to 2 s for `kind` to be logged at least `n` times.
  bool eventually_logged(const std::string& kind, std::size_t n) const {
    const auto deadline = Clock::now() + std::chrono::seconds(2);
    while (Clock::now() < deadline) {
      if (logged(kind) >= n) return true;
      std::this_thread::sleep_for(milliseconds(10));
    }
    return logged(kind) >= n;
  }

  // Acts until the robot faults (at most `acts` times); the fault's message, and how long the
  // failing act took.
  static std::string act_until_fault(ProtocolRobot& r, int acts, milliseconds* took = nullptr) {
    const std::vector<double> action{0.5, -0.5};
    for (int i = 0; i < acts; ++i) {
      const auto start = Clock::now();
      try {
        r.act(action);
      } catch (const RobotFault& e) {
        if (took) *took = std::chrono::duration_cast<milliseconds>(Clock::now() - start);
        return e.what();
      }
    }
    return "";
  }

  fido::testing::TempDir dir_;
  fs::path log_ = dir_.path() / "robot.log";
  std::unique_ptr<RobotServer> server_;
};

TEST_P(ProtocolRobotTest, AGoodRobotIsDescribedByItsHelloAndAnswersEveryAct) {
  ProtocolRobot r(robot("good"), options());
  const RobotSpec& spec = r.spec();
  EXPECT_EQ(spec.name, "bad-robot");
  EXPECT_EQ(spec.transport, GetParam() == Transport::pty ? "serial" : name_of(GetParam()));
  ASSERT_EQ(spec.sensor_dims, 2u);
  EXPECT_EQ(spec.sensors[1].name, "b");
  EXPECT_EQ(spec.action_min, (std::vector<double>{-1.0, -1.0}));
  EXPECT_EQ(spec.stop_action, (std::vector<double>{0.0, 0.0}));
  const std::vector<double> first = r.readings();
  for (int i = 0; i < 5; ++i) r.act(std::vector<double>{1.0, 1.0});
  // a moves by 0.1 u, b by 0.05 v per act; sense() is normalised from [0, 1] for b.
  const std::vector<double> now = r.readings();
  EXPECT_NEAR(now[0], std::min(1.0, first[0] + 0.5), 1e-9);
  EXPECT_NEAR(r.sense()[1], 2.0 * now[1] - 1.0, 1e-12);
  EXPECT_FALSE(r.take_reward().has_value());
  r.stop();
  EXPECT_TRUE(eventually_logged("stop", 1));
  EXPECT_EQ(logged("act"), 5u);
}

TEST_P(ProtocolRobotTest, RewardsFromTheRobotAreTakenOnce) {
  ProtocolRobot r(robot("reward"), options());
  EXPECT_FALSE(r.take_reward().has_value());  // none with the first sense
  r.act(std::vector<double>{0.0, 0.0});
  EXPECT_EQ(r.take_reward(), 0.5);
  EXPECT_FALSE(r.take_reward().has_value());
}

struct BadCase {
  const char* mode;
  const char* message;  // part of the fault's message
  bool stop_reaches_it;  // the link still works, so the robot hears the stop
};

TEST_P(ProtocolRobotTest, EveryBadAnswerIsAFaultThatSaysWhyAndStopsTheRobot) {
  const BadCase cases[] = {
      {"garbage", "not JSON", true},
      {"wrong-count", "expected 2 sense values, got 3", true},
      {"nan", "not JSON", true},
      {"range", "sensor a is outside its range [-1.0, 1.0]", true},
      {"huge", "longer than 65536 bytes", false},
      {"flood", "a line Fido did not ask for", true},
      {"silent", "no answer within 300 ms to {\"act\":[0.5,-0.5]}", true},
      // Asleep when the stop comes: a program is closed before it wakes, a socket's or a pty's
      // robot may read it later.
      {"slow", "no answer within 300 ms", false},
      {"exit", GetParam() == Transport::exec ? "exited with status 3" : "closed", false},
  };
  for (const BadCase& c : cases) {
    SCOPED_TRACE(c.mode);
    fs::remove(log_);
    ProtocolRobot r(robot(c.mode), options());
    milliseconds took{0};
    const std::string fault = act_until_fault(r, 5, &took);
    EXPECT_NE(fault.find(c.message), std::string::npos) << fault;
    // Never past the timeout (and what it takes to stop and close the program).
    EXPECT_LT(took.count(), kAnswerTimeout.count() + 1500) << fault;
    if (c.stop_reaches_it) {
      EXPECT_TRUE(eventually_logged("stop", 1)) << fault;
    }
    // Until a reconnect, the robot stays faulted.
    EXPECT_THROW(r.act(std::vector<double>{0.0, 0.0}), RobotFault);
    EXPECT_THROW(r.sense(), RobotFault);
    r.stop();  // never throws
    server_.reset();
  }
}

TEST_P(ProtocolRobotTest, ABrokenHelloIsRefusedAtStart) {
  try {
    ProtocolRobot r(robot("bad-hello"), options());
    ADD_FAILURE() << "a hello of version 2 was accepted";
  } catch (const RobotFault& e) {
    EXPECT_NE(std::string(e.what()).find("unsupported protocol version 2"), std::string::npos)
        << e.what();
  }
  server_.reset();
  try {
    ProtocolRobot r(robot("no-hello"), options());
    ADD_FAILURE() << "a sense line was taken for a hello";
  } catch (const RobotFault& e) {
    EXPECT_NE(std::string(e.what()).find("no \"fido\" version"), std::string::npos) << e.what();
  }
}

TEST_P(ProtocolRobotTest, AfterAFaultReconnectStartsAfresh) {
  // The garbage robot misbehaves from its second act on each connection.
  ProtocolRobot r(robot("garbage"), options());
  r.act(std::vector<double>{0.1, 0.1});
  EXPECT_NE(act_until_fault(r, 3).find("not JSON"), std::string::npos);
  // A pty's master sees the close a little later: give it time to wait for the next open.
  std::this_thread::sleep_for(milliseconds(100));
  r.reconnect();
  EXPECT_NO_THROW(r.act(std::vector<double>{0.1, 0.1}));
  EXPECT_TRUE(eventually_logged("hello", 2));
}

TEST_P(ProtocolRobotTest, ARobotThatGoesAwayIsAFault) {
  if (GetParam() == Transport::exec) {
    ProtocolRobot r(robot("exit", {"--after", "1"}), options());
    EXPECT_NE(act_until_fault(r, 2).find("exited with status 3"), std::string::npos);
    return;
  }
  // The device or server dies outright (a board unplugged, a robot switched off).
  ProtocolRobot r(robot("good"), options());
  r.act(std::vector<double>{0.1, 0.1});
  server_->kill_now();
  milliseconds took{0};
  const std::string fault = act_until_fault(r, 3, &took);
  EXPECT_FALSE(fault.empty());
  EXPECT_LT(took.count(), kAnswerTimeout.count() + 1500) << fault;
  // And it stays away: reconnecting fails with a message, without hanging.
  EXPECT_THROW(r.reconnect(), RobotFault);
}

INSTANTIATE_TEST_SUITE_P(Transports, ProtocolRobotTest,
                         ::testing::Values(Transport::exec, Transport::tcp, Transport::pty),
                         [](const auto& param) { return name_of(param.param); });

TEST(ProtocolRobotExec, TheProgramsStderrGoesToTheLogWithAPrefix) {
  std::vector<std::string> lines;
  std::mutex mutex;
  ProtocolRobotOptions o;
  o.log = [&](std::string_view line) {
    std::lock_guard lock(mutex);
    lines.emplace_back(line);
  };
  {
    ProtocolRobot r(RobotAddress::parse("exec:echo starting up >&2; exec python3 " + kBadRobot),
                    o);
    r.act(std::vector<double>{0.0, 0.0});
  }  // the destructor stops and reaps the program, and joins the stderr reader
  std::lock_guard lock(mutex);
  ASSERT_FALSE(lines.empty());
  EXPECT_EQ(lines.front(), "robot: starting up");
}

TEST(ProtocolRobotExec, AProgramThatIgnoresStdinClosingIsKilledInBoundedTime) {
  ProtocolRobotOptions o;
  o.log = [](std::string_view) {};
  const auto start = Clock::now();
  {
    // Ignores SIGTERM too: only SIGKILL ends it.
    ProtocolRobot r(RobotAddress::parse("exec:trap '' TERM; python3 " + kBadRobot +
                                        " --mode silent --after 1; sleep 30"),
                    o);
  }
  EXPECT_LT(Clock::now() - start, std::chrono::seconds(5));
}

TEST(ProtocolRobotExec, AProgramThatCannotStartIsAFaultNamingIt) {
  ProtocolRobotOptions o;
  o.log = [](std::string_view) {};
  o.hello_timeout = milliseconds(3000);
  try {
    ProtocolRobot r(RobotAddress::parse("exec:/nonexistent/robot"), o);
    ADD_FAILURE();
  } catch (const RobotFault& e) {
    EXPECT_NE(std::string(e.what()).find("exec:/nonexistent/robot"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("exited with status 127"), std::string::npos) << e.what();
  }
}

// The serial transport against a fake board on a pty that speaks exactly what
// examples/robots/arduino/fido_robot/fido_robot.ino speaks (tests/robots/test_examples.py checks
// the two against each other).
TEST(ProtocolRobotSerial, TrainsTheArduinoSketchsProtocolOverAPty) {
  fido::testing::TempDir dir;
  const fs::path log = dir.path() / "board.log";
  RobotServer board({"--log", log.string(), "--idle-exit", "20"},
                    std::string(FIDO_SOURCE_DIR) + "/examples/robots/fake_arduino.py");
  ProtocolRobotOptions o;
  o.answer_timeout = kAnswerTimeout;
  ProtocolRobot r(RobotAddress::parse("serial:" + board.where() + ",baud=115200"), o);
  EXPECT_EQ(r.spec().name, "arduino");
  EXPECT_EQ(r.spec().watchdog_ms, 500);
  ASSERT_EQ(r.spec().sensors.size(), 1u);
  EXPECT_EQ(r.spec().sensors[0].max, 1023.0);
  const double dark = r.readings()[0];
  for (int i = 0; i < 20; ++i) r.act(std::vector<double>{1.0, 1.0});
  EXPECT_GT(r.readings()[0], dark);  // driving forward, towards the light
  EXPECT_GE(r.sense()[0], -1.0);
  EXPECT_LE(r.sense()[0], 1.0);
  r.stop();
}

TEST(ProtocolRobotLinks, MissingDevicesAndClosedPortsAreFaults) {
  EXPECT_THROW(ProtocolRobot(RobotAddress::parse("serial:/nonexistent/ttyACM0")), RobotFault);
  EXPECT_THROW(ProtocolRobot(RobotAddress::parse("serial:/dev/null")), RobotFault);  // not a tty
  // Port 1 on loopback: nothing listens there.
  EXPECT_THROW(ProtocolRobot(RobotAddress::parse("tcp:127.0.0.1:1")), RobotFault);
}

}  // namespace
}  // namespace fido::serve
