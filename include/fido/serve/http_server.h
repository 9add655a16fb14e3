// The training app's HTTP server: the API of docs/protocol.md, its Server-Sent Events and the
// embedded training page, in front of one TrainingSession. Every request needs the access token.
//
// It is event-driven: one thread reads and writes every connection, so idle, half-sent and
// streaming connections cost memory, not threads. Commands wait for the session on worker
// threads, and STOP (POST /api/stop, or a mode change to paused) on a worker of its own. When the
// connections reach max_connections, the oldest one that has not yet shown the token is closed
// to make room, so a client without the token cannot keep the token holder out
// (docs/reliability.md, "STOP under attack").
#pragma once

#include <chrono>
#include <cstddef>
#include <memory>
#include <string>

#include "fido/serve/training_session.h"

namespace fido::serve {

struct ServerConfig {
  std::string host = "127.0.0.1";  // 0.0.0.0 serves every interface: say so explicitly
  int port = 8080;                 // 0 picks a free port
  std::string token;               // required, at least 16 characters
  std::size_t threads = 4;         // workers that wait on the session for commands, >= 1
  std::size_t max_event_streams = 100;  // more get 503
  // Open connections at most; kept below the process's open-file limit.
  std::size_t max_connections = 1000;
  // A connection that has not shown the token must send each whole request within this.
  std::chrono::milliseconds anonymous_timeout{5000};
  // A token holder's connection may idle this long between requests.
  std::chrono::milliseconds idle_timeout{60000};

  // Throws std::invalid_argument naming the first bad field.
  void validate() const;
};

// A fresh random token: 32 hex digits (128 bits) from the system's entropy source.
std::string random_token();
// Compares in time that depends only on the lengths, not on where they differ.
bool tokens_equal(const std::string& a, const std::string& b);

class HttpServer {
 public:
  // Binds at once; throws std::runtime_error when the address cannot be bound.
  HttpServer(TrainingSession& session, ServerConfig config);
  // stop().
  ~HttpServer();
  HttpServer(const HttpServer&) = delete;
  HttpServer& operator=(const HttpServer&) = delete;

  // The port bound (the chosen one when config.port was 0).
  int port() const;
  // Serves requests on a thread of its own until stop().
  void start();
  // Ends the event streams, stops listening and joins the thread. Idempotent.
  void stop();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace fido::serve
