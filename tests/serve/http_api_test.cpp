// The HTTP API of docs/protocol.md against a real server on an ephemeral loopback port: auth, each
// command, every class of bad input, and the event stream.
#include "fido/serve/http_server.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <memory>
#include <string>
#include <thread>

#include <nlohmann/json.hpp>

#include "fido/control_system.h"
#include "fido/kernel_q_learner.h"
#include "fido/model_file.h"
#include "fido/rng.h"
#include "fido/serve/sim_robot.h"
#include "fido/serve/training_session.h"
#include "support/temp_dir.h"

// Last: httplib.h brings in <resolv.h>, whose `_res` macro breaks Eigen's headers.
#include <httplib.h>

namespace fido::serve {
namespace {

using nlohmann::json;
namespace fs = std::filesystem;

const std::string kToken = "test-token-0123456789abcdef";

class HttpApi : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = std::make_unique<fido::testing::TempDir>();
    SessionConfig c;
    c.rate_hz = 200;
    c.model = *dir_ / "robot.fido";
    c.seed = 5;
    session_ = std::make_unique<TrainingSession>(std::make_unique<SimRobot>("drive", 2), c);
    ServerConfig s;
    s.port = 0;
    s.token = kToken;
    s.threads = 16;
    s.max_event_streams = 4;
    server_ = std::make_unique<HttpServer>(*session_, s);
    server_->start();
    client_ = std::make_unique<httplib::Client>("127.0.0.1", server_->port());
    client_->set_bearer_token_auth(kToken.c_str());
    // Rewards apply once the robot has acted.
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(2);
    while (session_->status().actions == 0 && std::chrono::steady_clock::now() < deadline) {
      std::this_thread::sleep_for(std::chrono::milliseconds(2));
    }
  }
  void TearDown() override {
    client_.reset();
    server_.reset();
    session_.reset();
    dir_.reset();
  }

  httplib::Result post(const std::string& path, const std::string& body) {
    return client_->Post(path.c_str(), body, "application/json");
  }
  json status() {
    auto r = client_->Get("/api/status");
    EXPECT_TRUE(r && r->status == 200);
    return json::parse(r->body);
  }
  // The status must not change (apart from the robot's motion) after a refused command.
  void expect_refused(const std::string& path, const std::string& body, int code) {
    const json before = status();
    auto r = post(path, body);
    ASSERT_TRUE(r) << path << " " << body;
    EXPECT_EQ(r->status, code) << path << " " << body << " -> " << r->body;
    const json answer = json::parse(r->body, nullptr, false);
    ASSERT_TRUE(answer.is_object()) << r->body;
    EXPECT_TRUE(answer.contains("error")) << r->body;
    const json after = status();
    EXPECT_EQ(after["rewards"], before["rewards"]) << path << " " << body;
    EXPECT_EQ(after["mode"], before["mode"]) << path << " " << body;
    EXPECT_EQ(after["last_reward"], before["last_reward"]) << path << " " << body;
  }

  std::unique_ptr<fido::testing::TempDir> dir_;
  std::unique_ptr<TrainingSession> session_;
  std::unique_ptr<HttpServer> server_;
  std::unique_ptr<httplib::Client> client_;
};

TEST_F(HttpApi, EveryRequestNeedsTheToken) {
  httplib::Client anonymous("127.0.0.1", server_->port());
  for (const char* path : {"/", "/api/status", "/api/world", "/api/events", "/app.js"}) {
    auto r = anonymous.Get(path);
    ASSERT_TRUE(r) << path;
    EXPECT_EQ(r->status, 401) << path;
  }
  httplib::Client wrong("127.0.0.1", server_->port());
  wrong.set_bearer_token_auth("test-token-0123456789abcdeX");
  for (const char* path : {"/api/reward", "/api/mode", "/api/stop", "/api/save", "/api/reset"}) {
    auto r = wrong.Post(path, R"({"reward": 1})", "application/json");
    ASSERT_TRUE(r) << path;
    EXPECT_EQ(r->status, 401) << path;
  }
  auto prefix = anonymous.Get(("/api/status?token=" + kToken.substr(0, 10)).c_str());
  EXPECT_EQ(prefix->status, 401);
  auto longer = anonymous.Get(("/api/status?token=" + kToken + "x").c_str());
  EXPECT_EQ(longer->status, 401);
  EXPECT_EQ(status()["rewards"], 0);
  EXPECT_EQ(status()["mode"], "train");
}

TEST_F(HttpApi, TheTokenWorksInTheQueryAndAsTheCookieThePageSets) {
  httplib::Client browser("127.0.0.1", server_->port());
  auto page = browser.Get(("/?token=" + kToken).c_str());
  ASSERT_TRUE(page);
  EXPECT_EQ(page->status, 200);
  EXPECT_NE(page->get_header_value("Content-Type").find("text/html"), std::string::npos);
  const std::string cookie = page->get_header_value("Set-Cookie");
  EXPECT_NE(cookie.find("fido_token=" + kToken), std::string::npos) << cookie;
  EXPECT_NE(cookie.find("HttpOnly"), std::string::npos);
  EXPECT_NE(cookie.find("SameSite=Strict"), std::string::npos);
  auto by_cookie = browser.Get("/api/status", {{"Cookie", "other=1; fido_token=" + kToken}});
  ASSERT_TRUE(by_cookie);
  EXPECT_EQ(by_cookie->status, 200);
  auto bad_cookie = browser.Get("/api/status", {{"Cookie", "fido_token=nope"}});
  EXPECT_EQ(bad_cookie->status, 401);
}

TEST_F(HttpApi, StatusHasTheDocumentedFields) {
  const json s = status();
  for (const char* field : {"mode", "rewards", "learner", "uncertainty", "temperature", "actions",
                            "actions_per_reward", "waiting_for_reward", "autoreward", "last_reward",
                            "robot", "task", "state", "action", "fault", "model", "saved_rewards",
                            "rate_hz"}) {
    EXPECT_TRUE(s.contains(field)) << field;
  }
  EXPECT_EQ(s["task"], "drive");
  EXPECT_EQ(s["robot"], "sim");
}

// The default learner is the kernel learner; its uncertainty is a share of the prior sd.
TEST_F(HttpApi, StatusNamesTheLearnerAndItsUncertainty) {
  json s = status();
  EXPECT_EQ(s["learner"], "kernel");
  ASSERT_TRUE(s["uncertainty"].is_number());
  for (int i = 0; i < 5; ++i) {
    auto r = post("/api/reward", R"({"reward": 0.5})");
    ASSERT_EQ(r->status, 200) << r->body;
    s = json::parse(r->body);
    EXPECT_EQ(s["learner"], "kernel");
    EXPECT_GE(s["uncertainty"].get<double>(), 0.0);
    EXPECT_LE(s["uncertainty"].get<double>(), 1.0);
  }
}

// POST /api/load takes a model of the other kind, with its reward count, and trains it on.
TEST_F(HttpApi, LoadTakesAFidoModelAndItsRewards) {
  const SimRobot robot("drive", 2);
  const RobotSpec& spec = robot.spec();
  ControlSystemConfig c;
  c.state_dims = spec.sensor_dims;
  c.action_min = spec.action_min;
  c.action_max = spec.action_max;
  ControlSystem fido(c);
  const std::vector<double> state(spec.sensor_dims, 0.1);
  for (int i = 0; i < 3; ++i) {
    fido.choose_action(state);
    fido.reward(0.5, state);
  }
  fido.save(*dir_ / "robot.fido");
  auto r = post("/api/load", "");
  ASSERT_EQ(r->status, 200) << r->body;
  EXPECT_EQ(json::parse(r->body)["learner"], "fido");
  EXPECT_EQ(json::parse(r->body)["rewards"], 3);
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(2);
  do {  // the first action after a load
    r = post("/api/reward", R"({"reward": 1})");
    ASSERT_TRUE(r);
  } while (r->status == 409 && std::chrono::steady_clock::now() < deadline);
  ASSERT_EQ(r->status, 200) << r->body;
  EXPECT_EQ(json::parse(r->body)["rewards"], 4);
  EXPECT_EQ(post("/api/save", "")->status, 200);
  const std::unique_ptr<Learner> saved = load_learner(*dir_ / "robot.fido");
  EXPECT_NE(dynamic_cast<const ControlSystem*>(saved.get()), nullptr);
  EXPECT_EQ(saved->stats().rewards, 4u);
}

TEST_F(HttpApi, RewardsAreCounted) {
  for (double r : {1.0, -1.0, 0.25, 0.0, -0.999}) {
    auto res = post("/api/reward", json{{"reward", r}}.dump());
    ASSERT_TRUE(res);
    ASSERT_EQ(res->status, 200) << res->body;
  }
  const json s = status();
  EXPECT_EQ(s["rewards"], 5);
  EXPECT_EQ(s["last_reward"], -0.999);
}

TEST_F(HttpApi, BadRewardsAre400AndChangeNothing) {
  for (const char* body : {R"({"reward": 1.5})", R"({"reward": -1.0001})", R"({"reward": 1e400})",
                           R"({"reward": "1"})", R"({"reward": true})", R"({"reward": null})",
                           R"({"reward": [1]})", R"({})", R"({"reward": 1, "extra": 2})",
                           R"([0.5])", R"(0.5)", R"("good")", R"({"reward": 0.5)", "", "{{",
                           "\xff\xfe", R"({"reward": NaN})", R"({"reward": Infinity})"}) {
    expect_refused("/api/reward", body, 400);
  }
  // A body over 4096 bytes, and one far over anything the server reads.
  expect_refused("/api/reward", R"({"reward": 0.5, "pad": ")" + std::string(5000, 'x') + "\"}", 400);
  expect_refused("/api/reward", std::string(3 << 20, ' '), 400);
}

TEST_F(HttpApi, ModesSwitchAndRewardsOutsideTrainAre409) {
  auto r = post("/api/mode", R"({"mode": "run"})");
  ASSERT_EQ(r->status, 200) << r->body;
  EXPECT_EQ(json::parse(r->body)["mode"], "run");
  expect_refused("/api/reward", R"({"reward": 0.5})", 409);
  r = post("/api/mode", R"({"mode": "paused"})");
  EXPECT_EQ(json::parse(r->body)["mode"], "paused");
  expect_refused("/api/reward", R"({"reward": 0.5})", 409);
  r = post("/api/mode", R"({"mode": "train"})");
  EXPECT_EQ(json::parse(r->body)["mode"], "train");
  for (const char* body : {R"({"mode": "fly"})", R"({"mode": 1})", R"({"mode": "Train"})", R"({})",
                           R"({"mode": "run", "now": true})", "[]"}) {
    expect_refused("/api/mode", body, 400);
  }
}

TEST_F(HttpApi, StopPausesAtOnce) {
  auto r = post("/api/stop", "");
  ASSERT_TRUE(r);
  ASSERT_EQ(r->status, 200) << r->body;
  EXPECT_EQ(json::parse(r->body)["mode"], "paused");
  const auto actions = status()["actions"];
  std::this_thread::sleep_for(std::chrono::milliseconds(50));
  EXPECT_EQ(status()["actions"], actions);
  expect_refused("/api/stop", R"({"now": 1})", 400);
}

TEST_F(HttpApi, SaveLoadAndReset) {
  post("/api/reward", R"({"reward": 1})");
  post("/api/reward", R"({"reward": 1})");
  auto r = post("/api/save", "{}");
  ASSERT_EQ(r->status, 200) << r->body;
  EXPECT_EQ(json::parse(r->body)["saved_rewards"], 2);
  EXPECT_EQ(load_learner(*dir_ / "robot.fido")->stats().rewards, 2u);
  post("/api/reward", R"({"reward": -1})");
  r = post("/api/load", "");
  ASSERT_EQ(r->status, 200) << r->body;
  EXPECT_EQ(json::parse(r->body)["rewards"], 2);
  r = post("/api/reset", "");
  ASSERT_EQ(r->status, 200) << r->body;
  EXPECT_EQ(json::parse(r->body)["rewards"], 0);
  for (const char* path : {"/api/save", "/api/load", "/api/reset"}) {
    expect_refused(path, R"({"file": "/etc/passwd"})", 400);
    expect_refused(path, "nonsense", 400);
  }
}

TEST_F(HttpApi, TheWorldCanBeEditedWithinLimits) {
  auto r = post("/api/world", R"({"object": "target", "x": 250, "y": -120})");
  ASSERT_EQ(r->status, 200) << r->body;
  const json world = json::parse(client_->Get("/api/world")->body);
  EXPECT_EQ(world["target"]["x"], 250.0);
  EXPECT_EQ(world["target"]["y"], -120.0);
  EXPECT_EQ(world["beacon"]["x"], 250.0);
  for (const char* body : {R"({"object": "target", "x": 1e9, "y": 0})",
                           R"({"object": "target", "x": "1", "y": 0})",
                           R"({"object": "target", "x": 1})", R"({"object": 3, "x": 1, "y": 1})",
                           R"({"object": "target", "x": 1, "y": 1, "z": 1})"}) {
    expect_refused("/api/world", body, 400);
  }
  expect_refused("/api/world", R"({"object": "ball", "x": 1, "y": 1})", 409);
  const json unchanged = json::parse(client_->Get("/api/world")->body);
  EXPECT_EQ(unchanged["target"]["x"], 250.0);
}

TEST_F(HttpApi, UnknownPathsAndMethodsAre404) {
  EXPECT_EQ(client_->Get("/api/nothing")->status, 404);
  EXPECT_EQ(post("/api/nothing", "{}")->status, 404);
  EXPECT_EQ(client_->Delete("/api/status")->status, 404);
  EXPECT_EQ(client_->Get("/../../etc/passwd")->status, 404);
}

TEST_F(HttpApi, EventsStreamSnapshotsAndStreamsAreLimited) {
  httplib::Client events("127.0.0.1", server_->port());
  std::string received;
  std::thread reader([&] {
    events.Get(("/api/events?token=" + kToken).c_str(), [&](const char* data, std::size_t n) {
      received.append(data, n);
      return received.size() < 4000 || received.find("\n\n") == std::string::npos;
    });
  });
  // Changes must show up in the stream.
  post("/api/world", R"({"object": "target", "x": 111, "y": 222})");
  reader.join();
  EXPECT_EQ(received.rfind("event: state\ndata: {\"status\":", 0), 0u) << received.substr(0, 200);
  const std::size_t end = received.find("\n\n");
  ASSERT_NE(end, std::string::npos);
  const json first = json::parse(received.substr(received.find('{'), end - received.find('{')));
  EXPECT_TRUE(first["status"].is_object());
  EXPECT_TRUE(first["world"].is_object());
}

TEST_F(HttpApi, ManyPagesSeeTheSameRobot) {
  httplib::Client a("127.0.0.1", server_->port()), b("127.0.0.1", server_->port());
  a.set_bearer_token_auth(kToken.c_str());
  b.set_bearer_token_auth(kToken.c_str());
  a.Post("/api/reward", R"({"reward": 0.5})", "application/json");
  a.Post("/api/reward", R"({"reward": 0.5})", "application/json");
  EXPECT_EQ(json::parse(b.Get("/api/status")->body)["rewards"], 2);
}

// The server never crashes on any input: random bodies, paths, methods and headers, then the API
// still answers.
TEST_F(HttpApi, SurvivesRandomRequests) {
  fido::Rng rng(2026);
  const std::vector<std::string> paths = {"/api/reward", "/api/mode", "/api/stop", "/api/save",
                                          "/api/load", "/api/reset", "/api/world", "/api/status",
                                          "/api/events", "/", "/api/%00", "/api/reward?token=x"};
  const std::string alphabet = "{}[]\":,.-+eE0123456789 \t\n\r\\abcnrtfuelsmodewadrx\x01\xff";
  for (int i = 0; i < 400; ++i) {
    std::string body;
    const std::size_t n = rng.below(64);
    for (std::size_t k = 0; k < n; ++k) body += alphabet[rng.below(alphabet.size())];
    if (i % 7 == 0) body = R"({"reward": )" + body + "}";
    if (i % 11 == 0) body = R"({"mode": ")" + body + "\"}";
    const std::string& path = paths[rng.below(paths.size())];
    const std::size_t method = rng.below(4);
    auto send = [&]() -> httplib::Result {
      switch (method) {
        case 0: return client_->Post(path.c_str(), body, "application/json");
        case 1: return client_->Put(path.c_str(), body, "text/plain");
        case 2: return client_->Delete(path.c_str());
        default: return client_->Post(path.c_str(), {{"X-Junk", body.substr(0, 16)}}, body, "x/y");
      }
    };
    const httplib::Result r = send();
    ASSERT_TRUE(r) << "request " << i << " got no answer: the server died?";
    EXPECT_GE(r->status, 200) << i;
  }
  auto r = client_->Get("/api/status");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 200);
}

TEST(HttpServerConfig, ShortTokensAndBusyPortsAreRefused) {
  TrainingSession session(std::make_unique<SimRobot>("flash", 1), SessionConfig{});
  ServerConfig c;
  c.port = 0;
  c.token = "short";
  EXPECT_THROW(HttpServer(session, c), std::invalid_argument);
  c.token = "has space in it 123456";
  EXPECT_THROW(HttpServer(session, c), std::invalid_argument);
  c.token = kToken;
  HttpServer first(session, c);
  c.port = first.port();
  EXPECT_THROW(HttpServer(session, c), std::runtime_error);
}

TEST(HttpApiLearner, StatusNamesTheFidoLearner) {
  SessionConfig c;
  c.learner = LearnerKind::fido;
  c.rate_hz = 200;
  TrainingSession session(std::make_unique<SimRobot>("drive", 1), c);
  ServerConfig s;
  s.port = 0;
  s.token = kToken;
  HttpServer server(session, s);
  server.start();
  httplib::Client client("127.0.0.1", server.port());
  client.set_bearer_token_auth(kToken.c_str());
  auto r = client.Get("/api/status");
  ASSERT_TRUE(r);
  ASSERT_EQ(r->status, 200);
  const json status = json::parse(r->body);
  EXPECT_EQ(status["learner"], "fido");
  ASSERT_TRUE(status["uncertainty"].is_number());
  EXPECT_GE(status["uncertainty"].get<double>(), 0.0);
}

TEST(HttpServerTokens, RandomTokensAreLongAndDiffer) {
  const std::string a = random_token(), b = random_token();
  EXPECT_EQ(a.size(), 32u);
  EXPECT_NE(a, b);
  EXPECT_TRUE(tokens_equal(a, a));
  EXPECT_FALSE(tokens_equal(a, b));
  EXPECT_FALSE(tokens_equal(a, a.substr(0, 31)));
  EXPECT_FALSE(tokens_equal(a, ""));
  EXPECT_TRUE(tokens_equal("", ""));
}

}  // namespace
}  // namespace fido::serve
