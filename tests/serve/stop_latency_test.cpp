// STOP never waits (issue 20): a STOP (TrainingSession::set_mode(paused), what /api/stop calls)
// pauses the session within 100 ms in every state a real robot can hold the learner thread in,
// against tests/robots/bad_robot.py: acting, waiting for a reward, the live pace, a reconnect's
// hello, a silent robot's answer deadline, a reconnect's back-off and its TCP connect. The bound
// asserted is 400 ms, for a loaded 2-core machine; each case prints what it measured.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "fido/serve/protocol_robot.h"
#include "fido/serve/training_session.h"
#include "support/temp_dir.h"

namespace fido::serve {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;
using std::chrono::milliseconds;
using fido::testing::TempDir;

const std::string kBadRobot = std::string(FIDO_SOURCE_DIR) + "/tests/robots/bad_robot.py";

#if defined(FIDO_TEST_TIME_SCALE)
constexpr long kTimeScale = FIDO_TEST_TIME_SCALE;  // an emulated target
#else
constexpr long kTimeScale = 1;
#endif
const milliseconds kBound{400 * kTimeScale};

std::string quoted(const std::string& text) { return "'" + text + "'"; }

// bad_robot.py over exec:, with `args`, logging to `log`.
std::string bad_robot(const std::string& args, const fs::path& log) {
  return "exec python3 " + quoted(kBadRobot) + " " + args + " --log " + quoted(log.string());
}

ProtocolRobotOptions options(milliseconds answer_timeout) {
  ProtocolRobotOptions o;
  o.answer_timeout = answer_timeout;
  o.hello_timeout = milliseconds(10000);
  o.log = [](std::string_view) {};
  return o;
}

std::size_t logged(const fs::path& log, const std::string& kind) {
  std::ifstream in(log);
  std::string line;
  std::size_t n = 0;
  while (std::getline(in, line)) n += line.find("\"" + kind + "\"") != std::string::npos;
  return n;
}

// Waits up to `limit` for `done`.
template <class F>
bool eventually(F done, milliseconds limit = milliseconds(5000)) {
  const auto deadline = Clock::now() + limit * kTimeScale;
  while (Clock::now() < deadline) {
    if (done()) return true;
    std::this_thread::sleep_for(milliseconds(5));
  }
  return done();
}

// Sends STOP and checks that it took effect within kBound: the call returned with the session
// paused. Returns the milliseconds it took.
double stop_and_measure(TrainingSession& session, const char* what) {
  const auto start = Clock::now();
  const SessionStatus after = session.set_mode(Mode::paused);
  const double took = std::chrono::duration<double, std::milli>(Clock::now() - start).count();
  EXPECT_EQ(after.mode, Mode::paused) << what;
  EXPECT_EQ(session.status().mode, Mode::paused) << what;
  EXPECT_LT(took, static_cast<double>(kBound.count())) << what;
  std::cout << "STOP " << what << ": " << took << " ms\n";
  return took;
}

SessionConfig train_config(Pace pace = Pace::lockstep) {
  SessionConfig c;
  c.rate_hz = 20.0;
  c.initial_mode = Mode::train;
  c.pace = pace;
  c.seed = 1;
  return c;
}

// A faulted session resuming: train, so that the loop reconnects the robot.
void resume(TrainingSession& session) { session.set_mode(Mode::train); }

TEST(StopNeverWaits, WhileTheRobotActs) {
  TempDir dir;
  const fs::path log = dir / "robot.log";
  // Every act takes 3 s to answer (the timeout is 5 s): STOP comes while one is in flight.
  auto robot = std::make_unique<ProtocolRobot>(
      RobotAddress::parse("exec:" + bad_robot("--mode slow --after 1 --delay-ms 3000", log)),
      options(milliseconds(5000)));
  TrainingSession session(std::move(robot), train_config());
  ASSERT_TRUE(eventually([&] { return logged(log, "act") >= 1; }));
  std::this_thread::sleep_for(milliseconds(100));
  stop_and_measure(session, "while the robot acts (a slow answer)");
  EXPECT_FALSE(session.status().fault.has_value());  // a STOP is no fault
}

TEST(StopNeverWaits, WhileASilentRobotsDeadlineRuns) {
  TempDir dir;
  const fs::path log = dir / "robot.log";
  auto robot = std::make_unique<ProtocolRobot>(
      RobotAddress::parse("exec:" + bad_robot("--mode silent --after 1", log)),
      options(milliseconds(5000)));
  TrainingSession session(std::move(robot), train_config());
  ASSERT_TRUE(eventually([&] { return logged(log, "act") >= 1; }));
  std::this_thread::sleep_for(milliseconds(200));
  stop_and_measure(session, "while a silent robot's read deadline runs");
  // The link still works: the robot heard the stop.
  EXPECT_TRUE(eventually([&] { return logged(log, "stop") >= 1; }));
}

TEST(StopNeverWaits, WhileWaitingForAReward) {
  TempDir dir;
  const fs::path log = dir / "robot.log";
  auto robot = std::make_unique<ProtocolRobot>(
      RobotAddress::parse("exec:" + bad_robot("--mode good", log)), options(milliseconds(2000)));
  TrainingSession session(std::move(robot), train_config());
  ASSERT_TRUE(eventually([&] { return session.status().waiting_for_reward; }));
  const std::size_t stops = logged(log, "stop");
  stop_and_measure(session, "while waiting for a reward");
  EXPECT_TRUE(eventually([&] { return logged(log, "stop") > stops; }));
}

TEST(StopNeverWaits, AtTheLivePace) {
  TempDir dir;
  const fs::path log = dir / "robot.log";
  auto robot = std::make_unique<ProtocolRobot>(
      RobotAddress::parse("exec:" + bad_robot("--mode good", log)), options(milliseconds(2000)));
  TrainingSession session(std::move(robot), train_config(Pace::live));
  ASSERT_TRUE(eventually([&] { return session.status().actions >= 5; }));
  stop_and_measure(session, "at the live pace");
  EXPECT_TRUE(eventually([&] { return logged(log, "stop") >= 1; }));
  const std::uint64_t acts = logged(log, "act");
  std::this_thread::sleep_for(milliseconds(200));
  EXPECT_EQ(logged(log, "act"), acts);  // paused: no act after the STOP
}

TEST(StopNeverWaits, AtTheLivePaceWhileASlowAnswerIsDue) {
  TempDir dir;
  const fs::path log = dir / "robot.log";
  auto robot = std::make_unique<ProtocolRobot>(
      RobotAddress::parse("exec:" + bad_robot("--mode slow --after 3 --delay-ms 1000", log)),
      options(milliseconds(2000)));
  TrainingSession session(std::move(robot), train_config(Pace::live));
  ASSERT_TRUE(eventually([&] { return logged(log, "act") >= 3; }));
  std::this_thread::sleep_for(milliseconds(100));
  stop_and_measure(session, "at the live pace, a slow answer due");
  // Training again: the late answer is read and dropped, and the robot goes on acting.
  resume(session);
  ASSERT_TRUE(eventually([&] { return logged(log, "act") >= 5; }));
  EXPECT_FALSE(session.status().fault.has_value()) << *session.status().fault;
  session.set_mode(Mode::paused);
}

// exec: a robot that exits at its first act; started again, it never sends a hello.
std::string exits_then_no_hello(const fs::path& dir) {
  const std::string marker = quoted((dir / "started").string());
  return "if [ -e " + marker + " ]; then exec sleep 30; fi; touch " + marker + "; " +
         bad_robot("--mode exit --after 1", dir / "robot.log");
}

TEST(StopNeverWaits, DuringAReconnectsHello) {
  TempDir dir;
  auto robot = std::make_unique<ProtocolRobot>(
      RobotAddress::parse("exec:" + exits_then_no_hello(dir.path())), options(milliseconds(2000)));
  TrainingSession session(std::move(robot), train_config());
  ASSERT_TRUE(eventually([&] { return session.status().fault.has_value(); }));
  resume(session);  // reconnects: the program starts and never says hello (10 s allowed)
  std::this_thread::sleep_for(milliseconds(300));
  stop_and_measure(session, "during a reconnect's hello");
  EXPECT_TRUE(session.status().fault.has_value());  // still to be reconnected
}

TEST(StopNeverWaits, DuringAReconnectsBackOff) {
  TempDir dir;
  const std::string marker = quoted((dir / "started").string());
  // Exits at its first act; started again, it exits at once, so each reconnect fails.
  const std::string command = "if [ -e " + marker + " ]; then exit 1; fi; touch " + marker + "; " +
                              bad_robot("--mode exit --after 1", dir / "robot.log");
  auto robot = std::make_unique<ProtocolRobot>(RobotAddress::parse("exec:" + command),
                                               options(milliseconds(2000)));
  TrainingSession session(std::move(robot), train_config());
  ASSERT_TRUE(eventually([&] { return session.status().fault.has_value(); }));
  resume(session);
  ASSERT_TRUE(eventually([&] {
    const auto fault = session.status().fault;
    return fault && fault->find("reconnecting failed") != std::string::npos;
  }));
  stop_and_measure(session, "during a reconnect's back-off");
}

// bad_robot.py --tcp-listen as a child process: its first line says the port.
class TcpRobot {
 public:
  explicit TcpRobot(const std::vector<std::string>& extra) {
    int out[2];
    if (pipe(out) != 0) throw std::runtime_error("pipe");
    std::vector<std::string> text = {"python3", kBadRobot, "--tcp-listen", "0"};
    text.insert(text.end(), extra.begin(), extra.end());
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
    std::string line;
    char c = 0;
    while (read(out[0], &c, 1) == 1 && c != '\n') line += c;
    close(out[0]);
    port_ = line.substr(line.find(' ') + 1);
  }
  ~TcpRobot() {
    kill(pid_, SIGKILL);
    int status = 0;
    waitpid(pid_, &status, 0);
  }
  const std::string& port() const { return port_; }

 private:
  pid_t pid_ = -1;
  std::string port_;
};

TEST(StopNeverWaits, DuringAReconnectsConnect) {
  TempDir dir;
  // Garbage at the first act ends the first connection; after it, every connect hangs.
  TcpRobot server({"--mode", "garbage", "--after", "1", "--hang-connects", "--idle-exit", "20",
                   "--log", (dir / "robot.log").string()});
  auto robot = std::make_unique<ProtocolRobot>(
      RobotAddress::parse("tcp:127.0.0.1:" + server.port()), options(milliseconds(2000)));
  TrainingSession session(std::move(robot), train_config());
  ASSERT_TRUE(eventually([&] { return session.status().fault.has_value(); }));
  std::this_thread::sleep_for(milliseconds(200));  // the server fills its queue
  resume(session);
  std::this_thread::sleep_for(milliseconds(300));  // the connect hangs (10 s allowed)
  stop_and_measure(session, "during a reconnect's connect");
}

}  // namespace
}  // namespace fido::serve
