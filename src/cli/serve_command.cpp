#include "serve_command.h"

#include <arpa/inet.h>
#include <ifaddrs.h>
#include <netinet/in.h>
#include <pthread.h>
#include <signal.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <mutex>
#include <ostream>
#include <stdexcept>

#include "cli.h"
#include "fido/errors.h"
#include "fido/serve/http_server.h"
#include "fido/serve/protocol_robot.h"
#include "fido/serve/sim_robot.h"
#include "fido/serve/training_session.h"
#include "live_options.h"
#include "terminal_qr.h"

namespace fido::cli {
namespace {

// The first non-loopback IPv4 address, for the URL a phone should open; empty when none.
std::string lan_address() {
  ifaddrs* list = nullptr;
  if (getifaddrs(&list) != 0) return {};
  std::string found;
  for (ifaddrs* a = list; a != nullptr && found.empty(); a = a->ifa_next) {
    if (a->ifa_addr == nullptr || a->ifa_addr->sa_family != AF_INET) continue;
    char text[INET_ADDRSTRLEN] = {};
    const auto* in = reinterpret_cast<const sockaddr_in*>(a->ifa_addr);
    if (inet_ntop(AF_INET, &in->sin_addr, text, sizeof text) == nullptr) continue;
    if (std::string(text).rfind("127.", 0) != 0) found = text;
  }
  freeifaddrs(list);
  return found;
}

std::string url_host(const std::string& host) {
  if (host == "0.0.0.0") {
    const std::string lan = lan_address();
    return lan.empty() ? "127.0.0.1" : lan;
  }
  if (host.find(':') != std::string::npos) return "[" + host + "]";
  return host;
}

// The session's options as the command line gave them. CLI11 checked each range as it parsed;
// SessionConfig::validate() is the one check of the whole, where the session consumes it.
serve::SessionConfig session_config(const ServeOptions& o) {
  serve::SessionConfig c;
  c.rate_hz = o.rate;
  // Not given: 1 until the robot is open and says what its task asks (run_serve).
  c.actions_per_reward = o.actions_per_reward == 0 ? 1 : o.actions_per_reward;
  c.autoreward = o.autoreward;
  if (!o.model.empty()) c.model = o.model;
  c.autosave_every = o.autosave;
  const auto mode = serve::parse_mode(o.mode);
  if (!mode) throw UsageError("--mode must be train, run or paused");
  c.initial_mode = *mode;
  c.seed = o.seed;
  const auto pace = serve::parse_pace(o.pace);
  if (!pace) throw UsageError("--pace must be lockstep or live");
  c.pace = *pace;
  parse_credit_window(o.credit_window, c.credit);
  if (!o.credit_rule.empty()) c.credit_rule = parse_credit_rule_option(o.credit_rule);
  if (!o.explore.empty()) c.explore = parse_explore(o.explore);
  if (!o.learner.empty()) {
    const auto kind = serve::parse_learner_kind(o.learner);
    if (!kind) throw UsageError("--learner must be kernel or fido");
    c.learner = *kind;
  }
  if (o.memory != 0) c.kernel_memory = o.memory;  // validate() refuses it for learner fido
  try {
    c.validate();
  } catch (const std::invalid_argument& e) {
    throw UsageError(e.what());
  }
  return c;
}

// The simulator, or a real robot over the robot protocol (its hello read before this returns).
std::unique_ptr<serve::Robot> open_robot(const ServeOptions& options, const Environment& env) {
  if (options.robot == "sim") {
    try {
      return std::make_unique<serve::SimRobot>(options.task, options.seed);
    } catch (const std::invalid_argument& e) {
      throw UsageError(std::string("--task: ") + e.what());
    }
  }
  serve::RobotAddress address;
  try {
    address = serve::RobotAddress::parse(options.robot);
  } catch (const std::invalid_argument& e) {
    throw UsageError(std::string("--robot: ") + e.what());
  }
  serve::ProtocolRobotOptions robot_options;
  robot_options.answer_timeout = std::chrono::milliseconds(options.robot_timeout_ms);
  robot_options.sensor_tolerance = options.sensor_tolerance;
  // The robot's stderr lines arrive on a thread of their own.
  robot_options.log = [&log = env.err](std::string_view line) {
    static std::mutex mutex;
    std::lock_guard lock(mutex);
    log << line << std::endl;
  };
  try {
    return std::make_unique<serve::ProtocolRobot>(std::move(address), robot_options);
  } catch (const serve::RobotFault& e) {
    throw std::runtime_error(std::string("the robot did not start: ") + e.what());
  }
}

}  // namespace

int run_serve(const ServeOptions& options, const Environment& env) {
  serve::SessionConfig config = session_config(options);
  serve::ServerConfig server_config;
  server_config.host = options.host;
  server_config.port = options.port;
  server_config.token = options.token;
  if (server_config.token.empty()) {
    const char* from_env = std::getenv("FIDO_TOKEN");
    server_config.token = from_env != nullptr && *from_env != '\0' ? from_env : serve::random_token();
  }
  try {
    server_config.validate();
  } catch (const std::invalid_argument& e) {
    throw UsageError(e.what());
  }

  // Signals are taken by sigwait() below, so every thread must block them: block them before any
  // thread starts (an exec: robot's stderr reader is one).
  sigset_t signals;
  sigemptyset(&signals);
  sigaddset(&signals, SIGINT);
  sigaddset(&signals, SIGTERM);
  pthread_sigmask(SIG_BLOCK, &signals, nullptr);

  std::unique_ptr<serve::Robot> robot = open_robot(options, env);
  if (options.actions_per_reward == 0) config.actions_per_reward = robot->spec().actions_per_reward;
  // A file-size limit (RLIMIT_FSIZE) must fail a save with EFBIG, reported in the status, rather
  // than kill the program that is driving the robot.
  signal(SIGXFSZ, SIG_IGN);

  const bool resumed = config.model && std::filesystem::exists(*config.model);
  serve::TrainingSession session(std::move(robot), config);
  serve::HttpServer server(session, server_config);
  server.start();

  const std::string url = "http://" + url_host(options.host) + ":" + std::to_string(server.port()) +
                          "/?token=" + server_config.token;
  env.out << "fido serve: " << url << '\n';
  const serve::SessionStatus status = session.status();
  // A model file runs as the kind that wrote it: say so when --learner asked for another.
  std::string learner = "learner " + std::string(serve::to_string(status.learner));
  if (resumed && !options.learner.empty() && status.learner != config.learner) {
    learner += " (the kind " + config.model->string() + " holds; --learner " + options.learner +
               " is for new models)";
  }
  if (resumed && options.memory != 0) {
    learner += " (--memory is for new models; " + config.model->string() + " keeps its own)";
  }
  const std::string robot_text = status.transport == "sim"
                                     ? "robot sim, task " + options.task
                                     : "robot " + status.robot + " (" + options.robot + ")";
  env.out << "fido serve: " << robot_text << ", " << learner << ", mode "
          << serve::to_string(status.mode) << ", " << status.rewards << " rewards so far"
          << (config.model ? ", model " + config.model->string() : std::string(", no --model"))
          << '\n';
  if (options.host == "127.0.0.1" || options.host == "localhost") {
    env.out << "fido serve: only this machine can connect; --host 0.0.0.0 lets a phone on your "
               "network in\n";
  }
  if (!options.quiet_qr) env.out << terminal_qr(url);
  env.out << "fido serve: Ctrl-C saves and stops" << std::endl;

  int signal_number = 0;
  sigwait(&signals, &signal_number);
  env.out << "fido serve: " << (signal_number == SIGTERM ? "SIGTERM" : "SIGINT")
          << ": saving and stopping" << std::endl;
  server.stop();
  session.shutdown();
  const serve::SessionStatus last = session.status();
  if (config.model) {
    if (last.save_error) {
      env.err << "fido serve: failed: saving " << config.model->string() << ": "
              << *last.save_error << '\n';
      return kExitFailure;
    }
    env.out << "fido serve: saved " << config.model->string() << " (" << last.rewards
            << " rewards)" << std::endl;
  }
  return kExitOk;
}

}  // namespace fido::cli
