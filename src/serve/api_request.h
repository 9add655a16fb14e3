// The training app's requests, decided without sockets or a session (docs/protocol.md): which
// token a request presents, which endpoint it names, and which command its JSON body asks for.
// The HTTP server runs what this decides; the fuzz target (fuzz/http_request_fuzz.cpp) calls it
// in-process on arbitrary bytes.
#pragma once

#include <cstddef>
#include <string>
#include <string_view>

#include "fido/serve/training_session.h"
#include "fido/sim/geometry.h"
#include "web_assets.h"

namespace fido::serve {

// The request bodies' limit: larger ones get 400.
inline constexpr std::size_t kMaxBodyBytes = 4096;

// The parts of a request that decide what it asks.
struct RequestHead {
  std::string_view method;  // "GET", "POST", ...
  std::string_view target;  // the path and query as sent, e.g. "/api/events?token=..."
  std::string_view authorization;  // the Authorization header, or empty
  std::string_view cookie;         // the Cookie header, or empty
};

// A command for the session, from a POST body.
struct Command {
  enum class Kind { reward, mode, stop, save, load, reset, move, unplug };
  Kind kind = Kind::stop;
  double reward = 0.0;       // reward
  Mode mode = Mode::paused;  // mode
  std::string object;        // move
  sim::Vec2 position{};      // move, in world px
  std::size_t motor = 0;     // unplug: 1-based
};

// What a request names, before its token is checked.
struct Route {
  enum class Kind { not_found, asset, status, world, events, command };
  Kind kind = Kind::not_found;
  const WebAsset* asset = nullptr;  // asset
  Command::Kind command{};          // command
};

// The token a request presents: the Authorization header's bearer token, else the query's
// `token`, else the `fido_token` cookie; empty when there is none.
std::string presented_token(const RequestHead& head);
// The endpoint that `method` and `target` name (HEAD as GET). Query and percent-encoding as a
// browser sends them.
Route route(const RequestHead& head);
// The command that `body` asks of a command route. Throws std::invalid_argument with the 400
// message for a body larger than kMaxBodyBytes, malformed JSON, a non-object, an unknown or
// missing field, a wrong type, a non-finite number or a coordinate beyond ±10000.
Command parse_command(Command::Kind kind, std::string_view body);
// Whether `command` stops the robot (POST /api/stop, or a mode change to paused): the server
// runs those on a worker of their own, so that they never wait behind other commands' workers.
bool is_stop(const Command& command);
// Runs `command` on the session; throws as the session's commands do.
SessionStatus run_command(TrainingSession& session, const Command& command);

}  // namespace fido::serve
