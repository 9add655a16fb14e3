// A training session on the simulated drive task behind an HTTP server on a free loopback port,
// started and past the robot's first action, for the tests that load the server (label `load`).
#pragma once

#include <chrono>
#include <cstdint>
#include <memory>
#include <string>
#include <thread>

#include "fido/serve/http_server.h"
#include "fido/serve/sim_robot.h"
#include "fido/serve/training_session.h"

namespace fido::serve::testing {

struct LoopbackServer {
  LoopbackServer(double rate_hz, const std::string& token)
      : session(std::make_unique<SimRobot>("drive", 1), session_config(rate_hz)),
        server(session, server_config(token)) {
    server.start();
    while (session.status().actions == 0) std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  int port() const { return server.port(); }

  TrainingSession session;
  HttpServer server;

 private:
  static SessionConfig session_config(double rate_hz) {
    SessionConfig c;
    c.rate_hz = rate_hz;
    c.seed = 1;
    return c;
  }
  static ServerConfig server_config(const std::string& token) {
    ServerConfig c;
    c.port = 0;
    c.token = token;
    return c;
  }
};

}  // namespace fido::serve::testing
