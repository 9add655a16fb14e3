// fido serve's request handling (src/serve/api_request.h) on any bytes, in-process, without
// sockets or a session. The first byte picks what the rest is:
//   - below 0x80: a command's body; its kind is the byte modulo 8 (reward, mode, stop, save, load,
//     reset, move, unplug), and the rest goes to parse_command() alone;
//   - 0x80 and above: a whole HTTP request, read by the server's parser (Boost.Beast, with the
//     server's limits), then its token, its route and, for a command, its body.
//
// Properties, for every input:
//   - nothing but std::invalid_argument (a 400) comes out of parse_command(); presented_token()
//     and route() never throw;
//   - a command that parses holds only what the session may be given: a finite reward, a known
//     mode, a finite position within ±10000 px, a motor in [1, 16];
//   - a reward that parses reads back the same from the body the server would write for it.
#include <boost/asio/buffer.hpp>
#include <boost/beast/http.hpp>

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <string_view>

#include <nlohmann/json.hpp>

#include "fuzz_target.h"
#include "serve/api_request.h"

namespace fido::fuzz {
namespace {

namespace http = boost::beast::http;
using serve::Command;

constexpr std::size_t kHeaderLimit = 8192;  // as src/serve/http_server.cpp reads requests

std::string_view view(boost::beast::string_view s) { return {s.data(), s.size()}; }

void check_command(Command::Kind kind, std::string_view body) {
  Command c;
  try {
    c = serve::parse_command(kind, body);
  } catch (const std::invalid_argument&) {
    return;  // a 400
  }
  FIDO_FUZZ_CHECK(c.kind == kind);
  switch (c.kind) {
    case Command::Kind::reward: {
      FIDO_FUZZ_CHECK(std::isfinite(c.reward));
      const std::string again = nlohmann::json{{"reward", c.reward}}.dump();
      FIDO_FUZZ_CHECK(serve::parse_command(kind, again).reward == c.reward);
      break;
    }
    case Command::Kind::mode:
      FIDO_FUZZ_CHECK(c.mode == serve::Mode::train || c.mode == serve::Mode::run ||
                      c.mode == serve::Mode::paused);
      break;
    case Command::Kind::move:
      FIDO_FUZZ_CHECK(std::isfinite(c.position.x) && std::isfinite(c.position.y));
      FIDO_FUZZ_CHECK(std::abs(c.position.x) <= 10000.0 && std::abs(c.position.y) <= 10000.0);
      break;
    case Command::Kind::unplug:
      FIDO_FUZZ_CHECK(c.motor >= 1 && c.motor <= 16);
      break;
    default: FIDO_FUZZ_CHECK(body.size() <= serve::kMaxBodyBytes); break;
  }
}

void check_request(std::string_view bytes) {
  http::request_parser<http::string_body> parser;
  parser.header_limit(kHeaderLimit);
  parser.body_limit(serve::kMaxBodyBytes);
  parser.eager(true);
  boost::system::error_code ec;
  while (!bytes.empty() && !parser.is_done()) {
    const std::size_t used = parser.put(boost::asio::buffer(bytes.data(), bytes.size()), ec);
    if (ec == http::error::need_more) break;
    if (ec) return;  // a 400
    if (used == 0) break;
    bytes.remove_prefix(used);
  }
  if (!parser.is_done()) {
    parser.put_eof(ec);
    if (ec || !parser.is_done()) return;
  }
  const auto& req = parser.get();
  const serve::RequestHead head{view(req.method_string()), view(req.target()),
                                view(req[http::field::authorization]), view(req[http::field::cookie])};
  (void)serve::presented_token(head);
  const serve::Route route = serve::route(head);
  FIDO_FUZZ_CHECK((route.kind == serve::Route::Kind::asset) == (route.asset != nullptr));
  if (route.kind == serve::Route::Kind::command) check_command(route.command, req.body());
}

}  // namespace
}  // namespace fido::fuzz

FIDO_FUZZ_TARGET(http_request) {
  if (size == 0) return 0;
  const std::string_view rest(reinterpret_cast<const char*>(data + 1), size - 1);
  if (data[0] < 0x80) {
    fido::fuzz::check_command(static_cast<fido::serve::Command::Kind>(data[0] % 8), rest);
  } else {
    fido::fuzz::check_request(rest);
  }
  return 0;
}
