#include "api_request.h"

#include <cmath>
#include <optional>
#include <stdexcept>
#include <vector>

#include <nlohmann/json.hpp>

namespace fido::serve {
namespace {

using nlohmann::json;

constexpr double kMaxCoordinate = 10000.0;  // px
constexpr std::string_view kCookieName = "fido_token";

int hex_value(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  return -1;
}

// %XX becomes its byte (a malformed escape stays as it is); in a query, '+' becomes a space.
std::string percent_decode(std::string_view text, bool query) {
  std::string out;
  out.reserve(text.size());
  for (std::size_t i = 0; i < text.size(); ++i) {
    if (text[i] == '%' && i + 2 < text.size() && hex_value(text[i + 1]) >= 0 &&
        hex_value(text[i + 2]) >= 0) {
      out.push_back(static_cast<char>(hex_value(text[i + 1]) * 16 + hex_value(text[i + 2])));
      i += 2;
    } else if (query && text[i] == '+') {
      out.push_back(' ');
    } else {
      out.push_back(text[i]);
    }
  }
  return out;
}

std::string_view path_of(std::string_view target) { return target.substr(0, target.find('?')); }

// The first `name=value` of the query, decoded.
std::optional<std::string> query_value(std::string_view target, std::string_view name) {
  const std::size_t mark = target.find('?');
  if (mark == std::string_view::npos) return std::nullopt;
  std::string_view query = target.substr(mark + 1);
  while (!query.empty()) {
    const std::size_t end = std::min(query.find('&'), query.size());
    const std::string_view pair = query.substr(0, end);
    const std::size_t eq = pair.find('=');
    if (percent_decode(pair.substr(0, eq), true) == name) {
      return eq == std::string_view::npos ? std::string() : percent_decode(pair.substr(eq + 1), true);
    }
    query.remove_prefix(std::min(end + 1, query.size()));
  }
  return std::nullopt;
}

std::optional<std::string_view> cookie_value(std::string_view cookies, std::string_view name) {
  for (std::size_t at = 0; at < cookies.size();) {
    while (at < cookies.size() && (cookies[at] == ' ' || cookies[at] == ';')) ++at;
    std::size_t end = cookies.find(';', at);
    if (end == std::string_view::npos) end = cookies.size();
    const std::string_view item = cookies.substr(at, end - at);
    if (item.size() > name.size() && item.substr(0, name.size()) == name && item[name.size()] == '=') {
      return item.substr(name.size() + 1);
    }
    at = end;
  }
  return std::nullopt;
}

using Fields = std::vector<std::string_view>;

// A JSON object with only `fields`, all of them present; or, when `fields` is empty, an empty body
// or "{}". Throws std::invalid_argument with the message for a 400.
json parse_body(std::string_view body, const Fields& fields) {
  if (body.size() > kMaxBodyBytes) {
    throw std::invalid_argument("the body is larger than " + std::to_string(kMaxBodyBytes) +
                                " bytes");
  }
  if (fields.empty() && body.find_first_not_of(" \t\r\n") == std::string_view::npos) {
    return json::object();
  }
  json parsed = json::parse(body.begin(), body.end(), nullptr, /*allow_exceptions=*/false);
  if (parsed.is_discarded()) throw std::invalid_argument("the body is not valid JSON");
  if (!parsed.is_object()) throw std::invalid_argument("the body must be a JSON object");
  for (const auto& item : parsed.items()) {
    bool known = false;
    for (std::string_view name : fields) known = known || item.key() == name;
    if (!known) throw std::invalid_argument("unknown field '" + item.key() + "'");
  }
  for (std::string_view name : fields) {
    if (!parsed.contains(name)) {
      throw std::invalid_argument("missing field '" + std::string(name) + "'");
    }
  }
  return parsed;
}

double number_field(const json& body, const char* name) {
  const json& v = body.at(name);
  if (!v.is_number()) throw std::invalid_argument(std::string("'") + name + "' must be a number");
  const double x = v.get<double>();
  if (!std::isfinite(x)) throw std::invalid_argument(std::string("'") + name + "' must be finite");
  return x;
}

}  // namespace

std::string presented_token(const RequestHead& head) {
  constexpr std::string_view kBearer = "Bearer ";
  if (head.authorization.substr(0, kBearer.size()) == kBearer) {
    return std::string(head.authorization.substr(kBearer.size()));
  }
  if (auto token = query_value(head.target, "token")) return *token;
  if (auto token = cookie_value(head.cookie, kCookieName)) return std::string(*token);
  return {};
}

Route route(const RequestHead& head) {
  const std::string path = percent_decode(path_of(head.target), false);
  const bool get = head.method == "GET" || head.method == "HEAD";
  if (get) {
    for (const WebAsset& asset : web_assets()) {
      const bool index = asset.name == "index.html";
      if ((index && path == "/") || (!index && path.size() == asset.name.size() + 1 &&
                                     path[0] == '/' && path.substr(1) == asset.name)) {
        return {Route::Kind::asset, &asset, {}};
      }
    }
    if (path == "/api/status") return {Route::Kind::status, nullptr, {}};
    if (path == "/api/world") return {Route::Kind::world, nullptr, {}};
    if (path == "/api/events") return {Route::Kind::events, nullptr, {}};
    return {};
  }
  if (head.method != "POST") return {};
  using K = Command::Kind;
  static const std::pair<std::string_view, K> kCommands[] = {
      {"/api/reward", K::reward}, {"/api/mode", K::mode},   {"/api/stop", K::stop},
      {"/api/save", K::save},     {"/api/load", K::load},   {"/api/reset", K::reset},
      {"/api/world", K::move},    {"/api/unplug", K::unplug}};
  for (const auto& [name, kind] : kCommands) {
    if (path == name) return {Route::Kind::command, nullptr, kind};
  }
  return {};
}

Command parse_command(Command::Kind kind, std::string_view body) {
  Command c;
  c.kind = kind;
  switch (kind) {
    case Command::Kind::reward: {
      c.reward = number_field(parse_body(body, {"reward"}), "reward");
      break;
    }
    case Command::Kind::mode: {
      const json parsed = parse_body(body, {"mode"});
      const json& v = parsed.at("mode");
      const auto mode = v.is_string() ? parse_mode(v.get<std::string>()) : std::nullopt;
      if (!mode) throw std::invalid_argument("'mode' must be \"train\", \"run\" or \"paused\"");
      c.mode = *mode;
      break;
    }
    case Command::Kind::move: {
      const json parsed = parse_body(body, {"object", "x", "y"});
      const json& object = parsed.at("object");
      if (!object.is_string()) throw std::invalid_argument("'object' must be a string");
      c.object = object.get<std::string>();
      c.position = {number_field(parsed, "x"), number_field(parsed, "y")};
      if (std::abs(c.position.x) > kMaxCoordinate || std::abs(c.position.y) > kMaxCoordinate) {
        throw std::invalid_argument("x and y must be within ±10000");
      }
      break;
    }
    case Command::Kind::unplug: {
      const json parsed = parse_body(body, {"motor"});
      const json& v = parsed.at("motor");
      if (!v.is_number_integer() || v.get<long long>() < 1 || v.get<long long>() > 16) {
        throw std::invalid_argument("'motor' must be an integer in [1, 16]");
      }
      c.motor = static_cast<std::size_t>(v.get<long long>());
      break;
    }
    case Command::Kind::stop:
    case Command::Kind::save:
    case Command::Kind::load:
    case Command::Kind::reset: parse_body(body, {}); break;
  }
  return c;
}

bool is_stop(const Command& command) {
  return command.kind == Command::Kind::stop ||
         (command.kind == Command::Kind::mode && command.mode == Mode::paused);
}

SessionStatus run_command(TrainingSession& session, const Command& command) {
  switch (command.kind) {
    case Command::Kind::reward: return session.reward(command.reward);
    case Command::Kind::mode: return session.set_mode(command.mode);
    case Command::Kind::stop: return session.set_mode(Mode::paused);
    case Command::Kind::save: return session.save();
    case Command::Kind::load: return session.load();
    case Command::Kind::reset: return session.reset();
    case Command::Kind::move: return session.move_object(command.object, command.position);
    case Command::Kind::unplug: return session.unplug_motor(command.motor);
  }
  throw std::logic_error("run_command: unknown command");
}

}  // namespace fido::serve
