// `fido serve`: the training app (docs/protocol.md). Options as typed, and the command itself.
#pragma once

#include <cstdint>
#include <string>

namespace fido::cli {

struct Environment;

struct ServeOptions {
  std::string robot = "sim";  // sim, exec:COMMAND, serial:DEVICE[,baud=N] or tcp:HOST:PORT
  int robot_timeout_ms = 500;
  double sensor_tolerance = 0.02;  // a share of each sensor's range, [0, 1]
  std::string task = "drive";
  std::string host = "127.0.0.1";
  int port = 8080;
  std::string token;  // empty: FIDO_TOKEN, else random
  std::string model;  // empty: none
  std::string learner;  // kernel or fido; empty: not given (kernel, or a --model file's kind)
  std::uint64_t autosave = 25;
  double rate = 10.0;
  std::uint64_t actions_per_reward = 0;  // 0: not given, the robot's own (its task's)
  bool autoreward = false;
  std::string mode = "train";
  std::string pace = "lockstep";         // lockstep or live
  std::string credit_window = "0.2,1.0";  // live: MIN,MAX seconds
  std::string credit_rule;                // live: a CreditRule's name; empty: the default
  std::string explore;                    // live: MODE[:HOLD]; empty: the learner's default
  std::uint64_t seed = 0;
  std::size_t memory = 0;  // a new kernel learner's memory in points; 0: not given (the default)
  bool quiet_qr = false;  // no QR code (scripts, tests)
};

// Runs the server until SIGINT or SIGTERM, then saves the model and returns the exit code.
int run_serve(const ServeOptions& options, const Environment& env);

}  // namespace fido::cli
