// `fido serve --robot exec:...` as a user runs it, with the example and the bad robots of
// examples/robots/ and tests/robots/: a robot fault pauses, shows why, keeps the model and
// reconnects on train; killing or freezing Fido stops the robot (its own dead-man watchdog).
#include <gtest/gtest.h>
#include <signal.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <functional>
#include <string>
#include <thread>
#include <vector>

#include <nlohmann/json.hpp>

#include "fido/model_file.h"
#include "serve/server_process.h"
#include "support/temp_dir.h"

// Last: httplib.h brings in <resolv.h>, whose `_res` macro breaks Eigen's headers.
#include <httplib.h>

namespace fido::serve {
namespace {

using nlohmann::json;
using testing::ServerProcess;
namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

const std::string kBinary = FIDO_CLI_PATH;
const std::string kSource = FIDO_SOURCE_DIR;

bool eventually(const std::function<bool()>& done, std::chrono::seconds limit) {
  const auto deadline = Clock::now() + limit;
  while (Clock::now() < deadline) {
    if (done()) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return done();
}

class RealRobotProgram : public ::testing::Test {
 protected:
  std::vector<std::string> args(const std::string& robot, std::vector<std::string> extra = {}) {
    std::vector<std::string> a = {"--robot", "exec:" + robot, "--port", "0", "--no-qr",
                                  "--rate", "100", "--robot-timeout", "300",
                                  "--model", model().string(), "--autosave", "0"};
    a.insert(a.end(), extra.begin(), extra.end());
    return a;
  }
  static httplib::Client client(const ServerProcess& p) {
    httplib::Client c("127.0.0.1", p.port());
    c.set_bearer_token_auth(p.token().c_str());
    return c;
  }
  static json status(const ServerProcess& p) {
    auto r = client(p).Get("/api/status");
    return r && r->status == 200 ? json::parse(r->body) : json();
  }
  static int post(const ServerProcess& p, const std::string& path, const std::string& body) {
    auto r = client(p).Post(path, body, "application/json");
    return r ? r->status : 0;
  }
  // The robot's log: how many lines mention `text`.
  std::size_t logged(const std::string& text) const {
    std::ifstream in(robot_log());
    std::string line;
    std::size_t n = 0;
    while (std::getline(in, line)) n += line.find(text) != std::string::npos;
    return n;
  }
  fs::path model() const { return dir_ / "robot.fido"; }
  fs::path robot_log() const { return dir_ / "robot.log"; }

  fido::testing::TempDir temp_;
  const fs::path& dir_ = temp_.path();
};

TEST_F(RealRobotProgram, AFaultPausesShowsWhyKeepsTheModelAndTrainReconnects) {
  // Good for three acts on each start, then an answer that is not JSON.
  const std::string robot = "python3 " + kSource + "/tests/robots/bad_robot.py --mode garbage " +
                            "--after 4 --log " + robot_log().string();
  ServerProcess p(kBinary, args(robot), dir_);
  ASSERT_TRUE(p.wait_until_listening()) << p.out() << p.err();
  EXPECT_NE(p.out().find("robot bad-robot (exec:"), std::string::npos) << p.out();
  json s = status(p);
  EXPECT_EQ(s["robot"], "bad-robot");
  EXPECT_EQ(s["transport"], "exec");
  ASSERT_EQ(s["sensors"].size(), 2u);
  EXPECT_EQ(s["sensors"][0]["name"], "a");
  EXPECT_EQ(s["actuators"][1]["name"], "v");
  // Reward each action until the fourth one's answer faults.
  int rewarded = 0;
  ASSERT_TRUE(eventually([&] {
    const int code = post(p, "/api/reward", R"({"reward": 0.5})");
    rewarded += code == 200;
    return !status(p)["fault"].is_null();
  }, std::chrono::seconds(10)));
  s = status(p);
  EXPECT_EQ(s["mode"], "paused");
  EXPECT_NE(s["fault"].get<std::string>().find("not JSON"), std::string::npos) << s.dump();
  EXPECT_EQ(s["rewards"], rewarded);
  EXPECT_EQ(rewarded, 3);
  EXPECT_GE(logged("\"stop\""), 1u);  // stop was sent before letting the program go
  // What was learned is in the file, and loads.
  ASSERT_TRUE(eventually([&] { return status(p)["saved_rewards"] == rewarded; },
                         std::chrono::seconds(5)));
  EXPECT_EQ(load_learner(model())->stats().rewards, 3u);
  // Train again: the program is started again and training goes on.
  EXPECT_EQ(post(p, "/api/mode", R"({"mode": "train"})"), 200);
  ASSERT_TRUE(eventually([&] {
    const json now = status(p);
    return now["mode"] == "train" && now["fault"].is_null();
  }, std::chrono::seconds(10))) << status(p).dump();
  EXPECT_EQ(logged("\"hello\""), 2u);
  ASSERT_TRUE(eventually([&] { return post(p, "/api/reward", R"({"reward": -0.5})") == 200; },
                         std::chrono::seconds(5)));
  EXPECT_EQ(status(p)["rewards"], 4);
  p.signal(SIGTERM);
  ASSERT_EQ(p.wait_for_exit(std::chrono::seconds(10)), 0) << p.err();
  EXPECT_EQ(load_learner(model())->stats().rewards, 4u);
}

TEST_F(RealRobotProgram, ARobotThatDoesNotStartFailsWithExit1AndALine) {
  ServerProcess p(kBinary, args("python3 " + kSource + "/tests/robots/bad_robot.py --mode bad-hello"),
                  dir_);
  EXPECT_EQ(p.wait_for_exit(std::chrono::seconds(15)), 1);
  EXPECT_NE(p.err().find("unsupported protocol version 2"), std::string::npos) << p.err();
  EXPECT_FALSE(fs::exists(model()));
}

TEST_F(RealRobotProgram, AModelForAnotherRobotIsRefusedNamingBothShapes) {
  {
    ServerProcess sim(kBinary, {"--port", "0", "--no-qr", "--task", "flash", "--model",
                                model().string()},
                      dir_);
    ASSERT_TRUE(sim.wait_until_listening()) << sim.err();
    sim.signal(SIGTERM);
    ASSERT_EQ(sim.wait_for_exit(std::chrono::seconds(10)), 0);
  }
  const auto before = fs::last_write_time(model());
  ServerProcess p(kBinary, args("python3 " + kSource + "/tests/robots/bad_robot.py"), dir_);
  EXPECT_EQ(p.wait_for_exit(std::chrono::seconds(15)), 1);
  EXPECT_NE(p.err().find("1 sensor and 1 action"), std::string::npos) << p.err();
  EXPECT_NE(p.err().find("2 sensors and 2 actions"), std::string::npos) << p.err();
  EXPECT_EQ(fs::last_write_time(model()), before);
}

// The robot must stop by itself when Fido dies (its stdin closes) or hangs (its dead-man
// watchdog: nothing heard for watchdog_ms).
TEST_F(RealRobotProgram, KillingOrFreezingFidoStopsTheExampleRobot) {
  const std::string robot = "python3 " + kSource + "/examples/robots/line_robot.py " +
                            "--watchdog-ms 300 --log " + robot_log().string();
  {
    ServerProcess p(kBinary, args(robot, {"--mode", "run"}), dir_);
    ASSERT_TRUE(p.wait_until_listening()) << p.out() << p.err();
    ASSERT_TRUE(eventually([&] { return logged("\"act\"") >= 5; }, std::chrono::seconds(5)));
    p.signal(SIGSTOP);  // Fido hangs: the robot hears nothing
    const auto frozen = Clock::now();
    ASSERT_TRUE(eventually([&] { return logged("\"watchdog\"") >= 1; }, std::chrono::seconds(3)));
    EXPECT_LT(Clock::now() - frozen, std::chrono::milliseconds(1500));
    p.signal(SIGCONT);
    const std::size_t acts = logged("\"act\"");
    ASSERT_TRUE(eventually([&] { return logged("\"act\"") > acts; }, std::chrono::seconds(5)));
    p.signal(SIGKILL);  // Fido dies without a word: the robot's stdin closes
    ASSERT_TRUE(eventually([&] { return logged("\"eof\"") >= 1; }, std::chrono::seconds(3)));
  }
}

}  // namespace
}  // namespace fido::serve
