// The training app's HTTP server: the API of docs/protocol.md, its Server-Sent Events and the
// embedded training page, in front of one TrainingSession. Every request needs the access token.
#pragma once

#include <cstddef>
#include <memory>
#include <string>

#include "fido/serve/training_session.h"

namespace fido::serve {

struct ServerConfig {
  std::string host = "127.0.0.1";  // 0.0.0.0 serves every interface: say so explicitly
  int port = 8080;                 // 0 picks a free port
  std::string token;               // required, at least 16 characters
  std::size_t threads = 160;       // workers; each open event stream holds one
  std::size_t max_event_streams = 100;  // more get 503, so commands always find a worker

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
