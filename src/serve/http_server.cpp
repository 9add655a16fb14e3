#include "fido/serve/http_server.h"

#include <httplib.h>
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <sys/socket.h>

#include <atomic>
#include <chrono>
#include <cstdint>
#include <random>
#include <stdexcept>
#include <thread>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "status_json.h"
#include "web_assets.h"

namespace fido::serve {
namespace {

using nlohmann::json;

constexpr std::size_t kMaxBodyBytes = 4096;
// Bodies up to this size are read and then refused with 400; larger ones are cut off by the
// library (413, which the error handler turns into 400 too).
constexpr std::size_t kMaxReadBytes = 1 << 20;
constexpr auto kEventInterval = std::chrono::milliseconds(33);  // at most 30 events/s per client
constexpr auto kPingInterval = std::chrono::seconds(15);
constexpr double kMaxCoordinate = 10000.0;

const char* const kCookieName = "fido_token";

void send_json(httplib::Response& res, int status, const json& body) {
  res.status = status;
  res.set_header("Cache-Control", "no-store");
  res.set_content(body.dump(), "application/json");
}

void send_error(httplib::Response& res, int status, const std::string& message) {
  send_json(res, status, json{{"error", message}});
}

// The token from the Authorization header, the query or the cookie, in that order.
std::string presented_token(const httplib::Request& req) {
  const std::string auth = req.get_header_value("Authorization");
  const std::string bearer = "Bearer ";
  if (auth.compare(0, bearer.size(), bearer) == 0) return auth.substr(bearer.size());
  if (req.has_param("token")) return req.get_param_value("token");
  const std::string cookies = req.get_header_value("Cookie");
  const std::string key = std::string(kCookieName) + "=";
  for (std::size_t at = 0; at < cookies.size();) {
    while (at < cookies.size() && (cookies[at] == ' ' || cookies[at] == ';')) ++at;
    std::size_t end = cookies.find(';', at);
    if (end == std::string::npos) end = cookies.size();
    if (cookies.compare(at, key.size(), key) == 0) {
      return cookies.substr(at + key.size(), end - at - key.size());
    }
    at = end;
  }
  return {};
}

// A command's body: a JSON object with only `allowed` fields, or empty when `allowed` is empty
// (then "{}" is accepted too). Throws std::invalid_argument with the message for a 400.
using Fields = std::vector<std::string>;

json parse_body(const httplib::Request& req, const Fields& allowed, const Fields& required) {
  if (req.body.size() > kMaxBodyBytes) {
    throw std::invalid_argument("the body is larger than " + std::to_string(kMaxBodyBytes) +
                                " bytes");
  }
  if (allowed.size() == 0 && req.body.find_first_not_of(" \t\r\n") == std::string::npos) {
    return json::object();
  }
  json body = json::parse(req.body, nullptr, /*allow_exceptions=*/false);
  if (body.is_discarded()) throw std::invalid_argument("the body is not valid JSON");
  if (!body.is_object()) throw std::invalid_argument("the body must be a JSON object");
  for (const auto& item : body.items()) {
    bool known = false;
    for (const std::string& name : allowed) known = known || item.key() == name;
    if (!known) throw std::invalid_argument("unknown field '" + item.key() + "'");
  }
  for (const std::string& name : required) {
    if (!body.contains(name)) throw std::invalid_argument("missing field '" + name + "'");
  }
  return body;
}

double number_field(const json& body, const char* name) {
  const json& v = body.at(name);
  if (!v.is_number()) throw std::invalid_argument(std::string("'") + name + "' must be a number");
  const double x = v.get<double>();
  if (!std::isfinite(x)) throw std::invalid_argument(std::string("'") + name + "' must be finite");
  return x;
}

}  // namespace

void ServerConfig::validate() const {
  if (host.empty()) throw std::invalid_argument("host must not be empty");
  if (port < 0 || port > 65535) throw std::invalid_argument("port must be in [0, 65535]");
  if (token.size() < 16) throw std::invalid_argument("the token must have at least 16 characters");
  for (char c : token) {
    if (c <= ' ' || c > '~' || c == ';' || c == '&' || c == '#' || c == '%' || c == '+') {
      throw std::invalid_argument("the token may hold only printable ASCII without ;&#%+ or spaces");
    }
  }
  if (threads < 4) throw std::invalid_argument("threads must be at least 4");
  if (max_event_streams + 2 > threads) {
    throw std::invalid_argument("max_event_streams must leave at least 2 threads for commands");
  }
}

std::string random_token() {
  std::random_device entropy;  // /dev/urandom on Linux
  static const char* const kHex = "0123456789abcdef";
  std::string token;
  for (int i = 0; i < 4; ++i) {
    std::uint32_t word = entropy();
    for (int j = 0; j < 8; ++j, word >>= 4) token.push_back(kHex[word & 0xF]);
  }
  return token;
}

bool tokens_equal(const std::string& a, const std::string& b) {
  const std::size_t n = std::max(a.size(), b.size());
  unsigned char diff = a.size() == b.size() ? 0 : 1;
  for (std::size_t i = 0; i < n; ++i) {
    const unsigned char x = i < a.size() ? static_cast<unsigned char>(a[i]) : 0;
    const unsigned char y = i < b.size() ? static_cast<unsigned char>(b[i]) : 0;
    diff = static_cast<unsigned char>(diff | (x ^ y));
  }
  return diff == 0;
}

struct HttpServer::Impl {
  Impl(TrainingSession& s, ServerConfig c) : session(s), config(std::move(c)) {}

  void routes() {
    const std::size_t threads = config.threads;
    server.new_task_queue = [threads] { return new httplib::ThreadPool(threads); };
    // SO_REUSEADDR only: the library's default adds SO_REUSEPORT, which would let a second
    // process bind the same port and take over some of the robot's connections.
    // The socket is remembered so that its listen backlog can be raised after the bind.
    server.set_socket_options([this](socket_t sock) {
      int yes = 1;
      setsockopt(sock, SOL_SOCKET, SO_REUSEADDR, &yes, sizeof yes);
      // Accepted sockets inherit it: a response written in pieces is not held back by Nagle's
      // algorithm waiting for the client's delayed ACK (40 ms per keep-alive request, measured).
      setsockopt(sock, IPPROTO_TCP, TCP_NODELAY, &yes, sizeof yes);
      listen_socket = sock;
    });
    server.set_payload_max_length(kMaxReadBytes);
    server.set_keep_alive_max_count(1000);
    server.set_read_timeout(10, 0);
    server.set_write_timeout(10, 0);

    server.set_pre_routing_handler([this](const httplib::Request& req, httplib::Response& res) {
      if (!tokens_equal(presented_token(req), config.token)) {
        send_error(res, 401, "a valid access token is needed (see the URL fido serve printed)");
        return httplib::Server::HandlerResponse::Handled;
      }
      return httplib::Server::HandlerResponse::Unhandled;
    });
    // Errors the library raises itself (413 for a huge body, 400 for a bad request line) get a
    // JSON message like ours; an oversized body is a bad request here (docs/protocol.md).
    server.set_error_handler([](const httplib::Request&, httplib::Response& res) {
      if (!res.body.empty()) return;
      if (res.status == 413) {
        send_error(res, 400, "the body is larger than " + std::to_string(kMaxBodyBytes) + " bytes");
      } else if (res.status == 404) {
        send_error(res, 404, "no such path");
      } else {
        send_error(res, res.status, "bad request");
      }
    });
    server.set_exception_handler(
        [](const httplib::Request&, httplib::Response& res, std::exception_ptr ep) {
          try {
            std::rethrow_exception(ep);
          } catch (const std::exception& e) {
            send_error(res, 500, e.what());
          } catch (...) {
            send_error(res, 500, "internal error");
          }
        });

    for (const WebAsset& asset : web_assets()) {
      const std::string path = asset.name == "index.html" ? "/" : "/" + std::string(asset.name);
      server.Get(path, [this, &asset](const httplib::Request&, httplib::Response& res) {
        // The page's own asset loads and calls then carry the token without putting it in URLs.
        res.set_header("Set-Cookie", std::string(kCookieName) + "=" + config.token +
                                         "; Path=/; HttpOnly; SameSite=Strict");
        res.set_header("Cache-Control", "no-store");
        res.set_header("X-Content-Type-Options", "nosniff");
        res.set_content(asset.body.data(), asset.body.size(), std::string(asset.content_type).c_str());
      });
    }

    server.Get("/api/status", [this](const httplib::Request&, httplib::Response& res) {
      send_json(res, 200, status_to_json(session.status()));
    });
    server.Get("/api/world", [this](const httplib::Request&, httplib::Response& res) {
      auto world = session.world_json();
      if (!world) return send_error(res, 404, "this robot has no world to show");
      res.set_header("Cache-Control", "no-store");
      res.set_content(*world, "application/json");
    });
    command("/api/reward", {"reward"}, {"reward"}, [this](const json& body) {
      return session.reward(number_field(body, "reward"));
    });
    command("/api/mode", {"mode"}, {"mode"}, [this](const json& body) {
      const json& v = body.at("mode");
      const auto mode = v.is_string() ? parse_mode(v.get<std::string>()) : std::nullopt;
      if (!mode) throw std::invalid_argument("'mode' must be \"train\", \"run\" or \"paused\"");
      return session.set_mode(*mode);
    });
    command("/api/stop", {}, {}, [this](const json&) { return session.set_mode(Mode::paused); });
    command("/api/save", {}, {}, [this](const json&) { return session.save(); });
    command("/api/load", {}, {}, [this](const json&) { return session.load(); });
    command("/api/reset", {}, {}, [this](const json&) { return session.reset(); });
    command("/api/world", {"object", "x", "y"}, {"object", "x", "y"}, [this](const json& body) {
      const json& object = body.at("object");
      if (!object.is_string()) throw std::invalid_argument("'object' must be a string");
      const double x = number_field(body, "x"), y = number_field(body, "y");
      if (std::abs(x) > kMaxCoordinate || std::abs(y) > kMaxCoordinate) {
        throw std::invalid_argument("x and y must be within ±10000");
      }
      return session.move_object(object.get<std::string>(), {x, y});
    });
    server.Get("/api/events", [this](const httplib::Request&, httplib::Response& res) {
      events(res);
    });
  }

  template <class Handler>
  void command(const std::string& path, Fields allowed, Fields required, Handler handler) {
    server.Post(path, [this, allowed, required, handler](const httplib::Request& req,
                                                          httplib::Response& res) {
      try {
        const json body = parse_body(req, allowed, required);
        send_json(res, 200, status_to_json(handler(body)));
      } catch (const std::invalid_argument& e) {
        send_error(res, 400, e.what());
      } catch (const CommandRefused& e) {
        send_error(res, 409, e.what());
      } catch (const std::exception& e) {
        send_error(res, 503, e.what());
      }
    });
  }

  void events(httplib::Response& res) {
    if (open_streams.fetch_add(1) >= config.max_event_streams) {
      open_streams.fetch_sub(1);
      return send_error(res, 503, "too many open event streams");
    }
    res.set_header("Cache-Control", "no-store");
    res.set_header("X-Accel-Buffering", "no");
    struct Stream {
      std::uint64_t sent = 0;
      bool first = true;
      std::chrono::steady_clock::time_point last_write = std::chrono::steady_clock::now();
    };
    auto stream = std::make_shared<Stream>();
    res.set_chunked_content_provider(
        "text/event-stream",
        [this, stream](std::size_t, httplib::DataSink& sink) {
          if (stopping) return false;
          if (!stream->first) {
            // Pace the stream, then wait for a change (or a ping's time).
            std::this_thread::sleep_for(kEventInterval);
            const auto waited = std::chrono::steady_clock::now() - stream->last_write;
            const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(kPingInterval - waited);
            const std::uint64_t now = session.wait_for_change(
                stream->sent, std::max(std::chrono::milliseconds(1),
                                       std::min(left, std::chrono::milliseconds(500))));
            if (stopping) return false;
            if (now == stream->sent) {
              if (std::chrono::steady_clock::now() - stream->last_write < kPingInterval) return true;
              static const char kPing[] = ": ping\n\n";
              stream->last_write = std::chrono::steady_clock::now();
              return sink.write(kPing, sizeof kPing - 1);
            }
          }
          stream->first = false;
          std::uint64_t version = 0;
          const auto doc = session.snapshot_json(&version);
          std::string message = "event: state\ndata: ";
          message += *doc;
          message += "\n\n";
          stream->sent = version;
          stream->last_write = std::chrono::steady_clock::now();
          return sink.write(message.data(), message.size());
        },
        [this](bool) { open_streams.fetch_sub(1); });
  }

  TrainingSession& session;
  ServerConfig config;
  httplib::Server server;
  int bound_port = -1;
  socket_t listen_socket = -1;
  std::atomic<std::size_t> open_streams{0};
  std::atomic<bool> stopping{false};
  std::thread thread;
  bool started = false;
};

HttpServer::HttpServer(TrainingSession& session, ServerConfig config) {
  config.validate();
  impl_ = std::make_unique<Impl>(session, std::move(config));
  impl_->routes();
  const ServerConfig& c = impl_->config;
  if (c.port == 0) {
    impl_->bound_port = impl_->server.bind_to_any_port(c.host);
  } else if (impl_->server.bind_to_port(c.host, c.port)) {
    impl_->bound_port = c.port;
  }
  if (impl_->bound_port <= 0) {
    throw std::runtime_error("cannot listen on " + c.host + ":" + std::to_string(c.port) +
                             " (in use, or not an address of this machine)");
  }
  // The library listens with a backlog of 5: when many pages connect at once, the kernel drops
  // the excess connection attempts and each one retries a full second later (measured: p99
  // reward round trip 1 s with 50 clients). Listening again on the socket raises the backlog.
  if (impl_->listen_socket >= 0) ::listen(impl_->listen_socket, SOMAXCONN);
}

HttpServer::~HttpServer() { stop(); }

int HttpServer::port() const { return impl_->bound_port; }

void HttpServer::start() {
  if (impl_->started) return;
  impl_->started = true;
  impl_->thread = std::thread([this] { impl_->server.listen_after_bind(); });
}

void HttpServer::stop() {
  if (!impl_ || impl_->stopping.exchange(true)) return;
  impl_->server.stop();
  if (impl_->thread.joinable()) impl_->thread.join();
}

}  // namespace fido::serve
