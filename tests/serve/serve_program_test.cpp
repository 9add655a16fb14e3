// The `fido serve` program as a user runs it: the start-up line, saving on SIGTERM and SIGINT,
// resuming after a restart, and bad options.
#include <gtest/gtest.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "fido/control_system.h"
#include "fido/kernel_q_learner.h"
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

const std::string kBinary = FIDO_CLI_PATH;

class ServeProgram : public ::testing::Test {
 protected:

  std::vector<std::string> args(std::vector<std::string> extra = {}) const {
    std::vector<std::string> a = {"--port", "0", "--no-qr", "--rate", "100",
                                  "--model", (dir_ / "robot.fido").string()};
    a.insert(a.end(), extra.begin(), extra.end());
    return a;
  }
  static httplib::Client client(const ServerProcess& p) {
    httplib::Client c("127.0.0.1", p.port());
    c.set_bearer_token_auth(p.token().c_str());
    return c;
  }
  // Posts `n` rewards, waiting for the robot's first action first.
  static void reward(const ServerProcess& p, int n) {
    httplib::Client c = client(p);
    for (int i = 0; i < n; ++i) {
      for (int tries = 0;; ++tries) {
        auto r = c.Post("/api/reward", R"({"reward": 0.5})", "application/json");
        ASSERT_TRUE(r);
        if (r->status == 200) break;
        ASSERT_EQ(r->status, 409) << r->body;  // no action yet
        ASSERT_LT(tries, 200);
        std::this_thread::sleep_for(std::chrono::milliseconds(10));
      }
    }
  }
  fs::path model() const { return dir_ / "robot.fido"; }

  fido::testing::TempDir temp_;
  const fs::path& dir_ = temp_.path();
};

TEST_F(ServeProgram, PrintsItsUrlWithARandomTokenAndListensOnLoopback) {
  ServerProcess p(kBinary, args(), dir_);
  ASSERT_TRUE(p.wait_until_listening()) << p.out() << p.err();
  EXPECT_EQ(p.token().size(), 32u);
  EXPECT_NE(p.out().find("http://127.0.0.1:"), std::string::npos) << p.out();
  httplib::Client c = client(p);
  auto r = c.Get("/api/status");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 200);
  p.signal(SIGTERM);
  EXPECT_EQ(p.wait_for_exit(std::chrono::seconds(10)), 0) << p.err();
}

TEST_F(ServeProgram, SigtermSavesAndARestartResumes) {
  {
    ServerProcess p(kBinary, args({"--token", "first-token-0123456789"}), dir_);
    ASSERT_TRUE(p.wait_until_listening()) << p.out() << p.err();
    EXPECT_EQ(p.token(), "first-token-0123456789");
    reward(p, 7);
    p.signal(SIGTERM);
    ASSERT_EQ(p.wait_for_exit(std::chrono::seconds(10)), 0) << p.err();
    EXPECT_NE(p.out().find("saved"), std::string::npos) << p.out();
  }
  EXPECT_EQ(load_learner(model())->stats().rewards, 7u);
  ServerProcess again(kBinary, args(), dir_);
  ASSERT_TRUE(again.wait_until_listening()) << again.out() << again.err();
  EXPECT_NE(again.out().find("7 rewards so far"), std::string::npos) << again.out();
  auto status = json::parse(client(again).Get("/api/status")->body);
  EXPECT_EQ(status["rewards"], 7);
  reward(again, 2);
  again.signal(SIGINT);
  ASSERT_EQ(again.wait_for_exit(std::chrono::seconds(10)), 0) << again.err();
  EXPECT_EQ(load_learner(model())->stats().rewards, 9u);
}

TEST_F(ServeProgram, AutosavesWhileRunning) {
  ServerProcess p(kBinary, args({"--autosave", "3"}), dir_);
  ASSERT_TRUE(p.wait_until_listening()) << p.out() << p.err();
  reward(p, 3);
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(5);
  while (!fs::exists(model()) && std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  ASSERT_TRUE(fs::exists(model()));
  EXPECT_EQ(load_learner(model())->stats().rewards, 3u);
}

// Actions per reward: what the task asks unless --actions-per-reward says otherwise.
TEST_F(ServeProgram, ActionsPerRewardAreTheTasksUnlessGiven) {
  const auto served = [&](std::vector<std::string> extra) {
    ServerProcess p(kBinary, args(std::move(extra)), dir_);
    EXPECT_TRUE(p.wait_until_listening()) << p.out() << p.err();
    const json status = json::parse(client(p).Get("/api/status")->body);
    p.signal(SIGTERM);
    EXPECT_EQ(p.wait_for_exit(std::chrono::seconds(10)), 0) << p.err();
    fs::remove(model());
    return status["actions_per_reward"].get<int>();
  };
  EXPECT_EQ(served({"--task", "drive-to-point"}), 4);  // the paper's every fourth action
  EXPECT_EQ(served({"--task", "drive-to-point", "--actions-per-reward", "2"}), 2);
  EXPECT_EQ(served({"--task", "fetch"}), 1);
  EXPECT_EQ(served({"--task", "drive", "--actions-per-reward", "3"}), 3);
}

// The start-up line's learner: kernel by default, fido with --learner fido; a --model file runs as
// its own kind, which the line names, and saving writes that kind back.
TEST_F(ServeProgram, TheLearnerIsKernelByDefaultAndTheLineNamesIt) {
  ServerProcess p(kBinary, args(), dir_);
  ASSERT_TRUE(p.wait_until_listening()) << p.out() << p.err();
  EXPECT_NE(p.out().find(", learner kernel, "), std::string::npos) << p.out();
  EXPECT_EQ(json::parse(client(p).Get("/api/status")->body)["learner"], "kernel");
  reward(p, 2);
  p.signal(SIGTERM);
  ASSERT_EQ(p.wait_for_exit(std::chrono::seconds(10)), 0) << p.err();
  EXPECT_NE(dynamic_cast<const KernelQLearner*>(load_learner(model()).get()), nullptr);
}

TEST_F(ServeProgram, AModelOfEitherKindContinuesAsItsKind) {
  for (const std::string kind : {"fido", "kernel"}) {
    const std::string other = kind == "fido" ? "kernel" : "fido";
    fs::remove(model());
    {
      ServerProcess p(kBinary, args({"--learner", kind}), dir_);
      ASSERT_TRUE(p.wait_until_listening()) << p.out() << p.err();
      EXPECT_NE(p.out().find(", learner " + kind + ", "), std::string::npos) << p.out();
      reward(p, 3);
      p.signal(SIGTERM);
      ASSERT_EQ(p.wait_for_exit(std::chrono::seconds(10)), 0) << p.err();
    }
    // No --learner: the file's kind. --learner of the other kind: still the file's, and said so.
    for (const std::vector<std::string>& extra :
         std::vector<std::vector<std::string>>{{}, {"--learner", other}}) {
      ServerProcess p(kBinary, args(extra), dir_);
      ASSERT_TRUE(p.wait_until_listening()) << p.out() << p.err();
      const std::string out = p.out();
      EXPECT_NE(out.find(", learner " + kind), std::string::npos) << out;
      EXPECT_NE(out.find("3 rewards so far"), std::string::npos) << out;
      if (!extra.empty()) {
        EXPECT_NE(out.find("--learner " + other + " is for new models"), std::string::npos) << out;
      }
      const json status = json::parse(client(p).Get("/api/status")->body);
      EXPECT_EQ(status["learner"], kind);
      EXPECT_EQ(status["rewards"], 3);
      p.signal(SIGTERM);
      ASSERT_EQ(p.wait_for_exit(std::chrono::seconds(10)), 0) << p.err();
    }
    ServerProcess p(kBinary, args(), dir_);
    ASSERT_TRUE(p.wait_until_listening()) << p.out() << p.err();
    reward(p, 1);
    p.signal(SIGTERM);
    ASSERT_EQ(p.wait_for_exit(std::chrono::seconds(10)), 0) << p.err();
    const std::unique_ptr<Learner> saved = load_learner(model());
    EXPECT_EQ(saved->stats().rewards, 4u) << kind;
    const bool is_kernel = dynamic_cast<const KernelQLearner*>(saved.get()) != nullptr;
    EXPECT_EQ(is_kernel, kind == "kernel");
  }
}

// A model for another robot: exit 1, a message naming both shapes, the file untouched.
TEST_F(ServeProgram, AModelForAnotherRobotIsRefusedAndLeftAsItIs) {
  KernelQLearnerConfig c;
  c.state_dims = 7;
  c.action_min = {0.0};
  c.action_max = {1.0};
  KernelQLearner(c).save(model());
  const auto size = fs::file_size(model());
  const auto written = fs::last_write_time(model());
  ServerProcess p(kBinary, args(), dir_);
  EXPECT_EQ(p.wait_for_exit(std::chrono::seconds(10)), 1);
  const std::string err = p.err();
  EXPECT_NE(err.find("robot.fido"), std::string::npos) << err;
  EXPECT_NE(err.find("7 sensors and 1 action in [0, 1]"), std::string::npos) << err;
  EXPECT_NE(err.find("this robot has "), std::string::npos) << err;
  EXPECT_EQ(std::count(err.begin(), err.end(), '\n'), 1) << err;
  EXPECT_EQ(fs::file_size(model()), size);
  EXPECT_EQ(fs::last_write_time(model()), written);
}

TEST_F(ServeProgram, TheTokenCanComeFromTheEnvironment) {
  ::setenv("FIDO_TOKEN", "env-token-0123456789abc", 1);
  ServerProcess p(kBinary, args(), dir_);
  ::unsetenv("FIDO_TOKEN");
  ASSERT_TRUE(p.wait_until_listening()) << p.out() << p.err();
  EXPECT_EQ(p.token(), "env-token-0123456789abc");
}

TEST_F(ServeProgram, ABadModelFileFailsAtStart) {
  { std::ofstream(model()) << "not a model"; }
  ServerProcess p(kBinary, args(), dir_);
  EXPECT_EQ(p.wait_for_exit(std::chrono::seconds(10)), 1);
  EXPECT_NE(p.err().find("robot.fido"), std::string::npos) << p.err();
}

TEST_F(ServeProgram, BadOptionsExit2WithOneLine) {
  for (const std::vector<std::string>& bad :
       std::vector<std::vector<std::string>>{{"--port", "70000"},
                                             {"--port", "-1"},
                                             {"--task", "juggle"},
                                             {"--token", "short"},
                                             {"--rate", "0"},
                                             {"--actions-per-reward", "0"},
                                             {"--mode", "fly"},
                                             {"--robot", "mars-rover"},
                                             {"--learner", "discrete"},
                                             {"--learner", ""},
                                             {"--pace", "fast"},
                                             {"--credit-window", "1.0,0.2"},
                                             {"--credit-window", "0.2;1.0"},
                                             {"--credit-rule", "guess"},
                                             {"--explore", "wander"},
                                             {"--explore", "offset:-1"},
                                             {"--memory", "4"},
                                             {"--memory", "2000"},
                                             {"--memory", "many"},
                                             {"--learner", "fido", "--memory", "64"},
                                             {"--bogus"}}) {
    ServerProcess p(kBinary, args(bad), dir_);
    EXPECT_EQ(p.wait_for_exit(std::chrono::seconds(10)), 2) << bad[0];
    const std::string err = p.err();
    EXPECT_EQ(std::count(err.begin(), err.end(), '\n'), 1) << bad[0] << ": " << err;
    EXPECT_TRUE(p.out().empty()) << bad[0] << ": " << p.out();
  }
}

TEST_F(ServeProgram, ABusyPortFailsWithExit1) {
  ServerProcess first(kBinary, args(), dir_ );
  ASSERT_TRUE(first.wait_until_listening()) << first.err();
  const fs::path other = dir_ / "other";
  fs::create_directories(other);
  ServerProcess second(kBinary, {"--port", std::to_string(first.port()), "--no-qr"}, other);
  EXPECT_EQ(second.wait_for_exit(std::chrono::seconds(10)), 1);
  EXPECT_NE(second.err().find("cannot listen"), std::string::npos) << second.err();
}

}  // namespace
}  // namespace fido::serve
