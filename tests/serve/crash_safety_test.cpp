// Crash safety of `fido serve`'s model file (issue 14, part 4), with the program as a process:
//   - SIGKILL at 100 seeded random moments while rewards are posted and every reward is saved
//     (--autosave 1): after every kill the model loads, never goes back to fewer rewards, and
//     the next start leaves no temporary file behind;
//   - a full disk, played by a file-size limit (RLIMIT_FSIZE) below the model's size: the old
//     model stays intact, the error shows in /api/status, and the server keeps running and
//     learning.
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <thread>
#include <vector>

#include <nlohmann/json.hpp>

#include "fido/control_system.h"
#include "fido/kernel_q_learner.h"
#include "fido/model_file.h"
#include "fido/rng.h"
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
const std::string kToken = "crash-test-token-0123456789";
constexpr int kKills = 100;

class CrashSafety : public ::testing::Test {
 protected:
  fs::path model() const { return dir_ / "robot.fido"; }
  std::vector<std::string> args(const std::string& autosave) const {
    return {"--port", "0", "--no-qr", "--rate", "200", "--token", kToken, "--autosave", autosave,
            "--model", model().string()};
  }
  // Temporary files of the model's writer in the folder.
  std::vector<std::string> leftovers() const {
    std::vector<std::string> found;
    for (const auto& entry : fs::directory_iterator(dir_)) {
      const std::string name = entry.path().filename().string();
      if (name.find(".tmp-") != std::string::npos) found.push_back(name);
    }
    return found;
  }
  static httplib::Client client(const ServerProcess& p) {
    httplib::Client c("127.0.0.1", p.port());
    c.set_bearer_token_auth(kToken.c_str());
    c.set_keep_alive(true);
    c.set_read_timeout(5, 0);
    return c;
  }
  static json status(const ServerProcess& p) {
    auto r = client(p).Get("/api/status");
    if (!r || r->status != 200) return json();
    return json::parse(r->body);
  }
  // Posts rewards until `n` were applied (a reward waits for the robot's next action: 409).
  static void reward(const ServerProcess& p, int n) {
    httplib::Client c = client(p);
    for (int applied = 0, tries = 0; applied < n; ++tries) {
      ASSERT_LT(tries, 2000);
      auto r = c.Post("/api/reward", R"({"reward": 0.5})", "application/json");
      ASSERT_TRUE(r);
      if (r->status == 200) {
        ++applied;
      } else {
        ASSERT_EQ(r->status, 409) << r->body;
        std::this_thread::sleep_for(std::chrono::milliseconds(2));
      }
    }
  }
  static std::string slurp(const fs::path& file) {
    std::ifstream in(file, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
  }

  fido::testing::TempDir temp_;
  const fs::path& dir_ = temp_.path();
};

TEST_F(CrashSafety, SigkillWhileSavingEveryRewardNeverBreaksTheModel) {
  Rng rng(14);
  std::uint64_t saved_rewards = 0;  // in the model file after the last kill
  int models_loaded = 0, left_by_a_kill = 0;
  for (int kill = 0; kill < kKills; ++kill) {
    ServerProcess p(kBinary, args("1"), dir_);
    ASSERT_TRUE(p.wait_until_listening()) << "kill " << kill << ": " << p.out() << p.err();
    EXPECT_TRUE(leftovers().empty()) << "kill " << kill << ": " << leftovers().front();
    if (kill > 0 && fs::exists(model())) {
      const json s = status(p);
      ASSERT_TRUE(s.is_object());
      EXPECT_EQ(s["rewards"].get<std::uint64_t>(), saved_rewards) << "kill " << kill;
    }
    std::atomic<bool> done{false};
    std::thread rewarder([&] {
      httplib::Client c = client(p);
      c.set_read_timeout(0, 200000);
      while (!done) c.Post("/api/reward", R"({"reward": 0.5})", "application/json");
    });
    std::this_thread::sleep_for(std::chrono::milliseconds(20 + rng.below(180)));
    p.signal(SIGKILL);
    p.wait_for_exit(std::chrono::seconds(10));
    done = true;
    rewarder.join();
    left_by_a_kill += leftovers().empty() ? 0 : 1;
    if (!fs::exists(model())) continue;  // killed before its first save finished
    try {
      const std::uint64_t rewards = load_learner(model())->stats().rewards;
      EXPECT_GE(rewards, saved_rewards) << "kill " << kill << ": an older model replaced a newer one";
      saved_rewards = rewards;
      ++models_loaded;
    } catch (const std::exception& e) {
      ADD_FAILURE() << "kill " << kill << ": the model does not load: " << e.what();
    }
  }
  // The next start clears what the last kill left.
  ServerProcess last(kBinary, args("1"), dir_);
  ASSERT_TRUE(last.wait_until_listening()) << last.err();
  EXPECT_TRUE(leftovers().empty());
  std::printf("%d kills: the model loaded after %d (the rest came before the first save), %llu "
              "rewards in the end; %d kills left a temporary file, removed by the next start\n",
              kKills, models_loaded, static_cast<unsigned long long>(saved_rewards), left_by_a_kill);
  EXPECT_GE(models_loaded, kKills * 9 / 10);
  EXPECT_GT(saved_rewards, static_cast<std::uint64_t>(kKills));
}

TEST_F(CrashSafety, AFullDiskKeepsTheOldModelReportsTheErrorAndTheServerLearnsOn) {
  // Enough rewards that half the model is far above what the program prints: the default kernel
  // learner's file grows with the points it keeps (about 6.5 KB at 30 rewards).
  constexpr int kTrained = 60;
  {
    ServerProcess p(kBinary, args("0"), dir_);
    ASSERT_TRUE(p.wait_until_listening()) << p.err();
    reward(p, kTrained);
    p.signal(SIGTERM);
    ASSERT_EQ(p.wait_for_exit(std::chrono::seconds(10)), 0) << p.err();
  }
  const std::string before = slurp(model());
  ASSERT_GT(before.size(), 8192u);
  // A limit below the model's size, above what the program prints.
  ServerProcess p(kBinary, args("1"), dir_, static_cast<rlim_t>(before.size() / 2));
  ASSERT_TRUE(p.wait_until_listening()) << p.err();
  EXPECT_EQ(status(p)["rewards"], kTrained);
  EXPECT_TRUE(status(p)["save_error"].is_null());

  reward(p, 5);  // each one saves, and each save fails
  json s;
  for (int i = 0; i < 500 && !(s = status(p))["save_error"].is_string(); ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  ASSERT_TRUE(s["save_error"].is_string()) << s.dump();
  const std::string error = s["save_error"];
  EXPECT_NE(error.find("robot.fido"), std::string::npos) << error;
  EXPECT_NE(error.find("File too large"), std::string::npos) << error;
  EXPECT_EQ(s["saved_rewards"], kTrained);
  auto save = client(p).Post("/api/save", "", "application/json");
  ASSERT_TRUE(save);
  EXPECT_EQ(save->status, 503) << save->body;
  EXPECT_NE(save->body.find("File too large"), std::string::npos) << save->body;

  EXPECT_EQ(slurp(model()), before) << "the old model changed";
  EXPECT_TRUE(leftovers().empty());
  // Still running and learning.
  reward(p, 5);
  s = status(p);
  EXPECT_EQ(s["rewards"], kTrained + 10);
  EXPECT_EQ(s["mode"], "train");
  p.signal(SIGTERM);
  EXPECT_EQ(p.wait_for_exit(std::chrono::seconds(10)), 1) << "the final save fails too";
  EXPECT_NE(p.err().find("File too large"), std::string::npos) << p.err();
  EXPECT_EQ(slurp(model()), before);
  EXPECT_TRUE(leftovers().empty());
}

}  // namespace
}  // namespace fido::serve
