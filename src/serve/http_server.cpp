#include "fido/serve/http_server.h"

#include <sys/resource.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <cstdint>
#include <future>
#include <limits>
#include <list>
#include <optional>
#include <random>
#include <stdexcept>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include <boost/asio/ip/tcp.hpp>
#include <boost/asio/post.hpp>
#include <boost/asio/steady_timer.hpp>
#include <boost/asio/thread_pool.hpp>
#include <boost/asio/write.hpp>
#include <boost/beast/core/flat_buffer.hpp>
#include <boost/beast/http.hpp>
#include <nlohmann/json.hpp>

#include "api_request.h"
#include "status_json.h"
#include "web_assets.h"

namespace fido::serve {
namespace {

namespace asio = boost::asio;
namespace beast = boost::beast;
namespace http = beast::http;
using tcp = asio::ip::tcp;
using Clock = std::chrono::steady_clock;
using error_code = boost::system::error_code;
using nlohmann::json;
using Response = http::response<http::string_body>;

constexpr std::size_t kHeaderLimit = 8192;       // bytes of request line and headers
constexpr std::size_t kBufferLimit = 64 * 1024;  // bytes read ahead on one connection
// A body over kMaxBodyBytes is read and thrown away, so that the client sees its 400; one over
// this closes the connection after the 400 instead.
constexpr std::uint64_t kMaxDrainBytes = 16u << 20;
constexpr auto kWriteTimeout = std::chrono::seconds(10);
constexpr auto kEventInterval = std::chrono::milliseconds(33);  // at most 30 events/s per client
constexpr auto kPingInterval = std::chrono::seconds(15);
constexpr auto kAcceptRetry = std::chrono::milliseconds(50);
// Open files kept for everything but connections: model files, the robot, the standard streams.
constexpr std::size_t kReservedFiles = 64;
constexpr std::string_view kCookieName = "fido_token";

Response json_response(unsigned status, const json& body) {
  Response res{static_cast<http::status>(status), 11};
  res.set(http::field::cache_control, "no-store");
  res.set(http::field::content_type, "application/json");
  res.body() = body.dump();
  return res;
}

Response error_response(unsigned status, const std::string& message) {
  return json_response(status, json{{"error", message}});
}

std::string body_too_large() {
  return "the body is larger than " + std::to_string(kMaxBodyBytes) + " bytes";
}

// One chunk of a chunked response body.
std::string chunk(std::string_view data) {
  static const char* const kHex = "0123456789abcdef";
  std::string size;
  for (std::size_t n = data.size(); n > 0 || size.empty(); n /= 16) size.insert(size.begin(), kHex[n % 16]);
  std::string out = size + "\r\n";
  out += data;
  out += "\r\n";
  return out;
}

std::string_view view(beast::string_view s) { return {s.data(), s.size()}; }

// Whether a read failed on what the client sent (answered with 400), rather than on the
// connection: the client left, a socket error, or the deadline closed the socket.
bool is_malformed(const error_code& ec) {
  return ec.category() == http::make_error_code(http::error::bad_target).category() &&
         ec != http::error::end_of_stream && ec != http::error::partial_message;
}

Response run_on_session(TrainingSession& session, const Command& command) {
  try {
    return json_response(200, status_to_json(run_command(session, command)));
  } catch (const std::invalid_argument& e) {
    return error_response(400, e.what());
  } catch (const CommandRefused& e) {
    return error_response(409, e.what());
  } catch (const std::exception& e) {
    return error_response(503, e.what());
  }
}

// The connections this process can hold: max_connections, or fewer when the open-file limit
// is lower.
std::size_t connection_cap(std::size_t max_connections) {
  rlimit limit{};
  if (::getrlimit(RLIMIT_NOFILE, &limit) != 0 || limit.rlim_cur == RLIM_INFINITY) {
    return max_connections;
  }
  const auto files = static_cast<std::size_t>(limit.rlim_cur);
  const std::size_t usable = files > 2 * kReservedFiles ? files - kReservedFiles : files / 2;
  return std::min(max_connections, usable);
}

tcp::endpoint resolve(asio::io_context& io, const std::string& host, int port) {
  error_code ec;
  const auto address = asio::ip::make_address(host, ec);
  if (!ec) return {address, static_cast<std::uint16_t>(port)};
  tcp::resolver resolver(io);
  const auto found = resolver.resolve(host, std::to_string(port), ec);
  if (ec || found.empty()) throw std::runtime_error("cannot listen on " + host + ": unknown host");
  return *found.begin();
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
  if (threads < 1 || threads > 256) throw std::invalid_argument("threads must be in [1, 256]");
  if (max_connections < max_event_streams + 8) {
    throw std::invalid_argument("max_connections must exceed max_event_streams by at least 8");
  }
  if (anonymous_timeout.count() <= 0 || idle_timeout.count() <= 0) {
    throw std::invalid_argument("the timeouts must be positive");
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

namespace {

class HttpConnection;

// Everything below runs on the server's one I/O thread, except what is posted to the workers.
struct ServerState {
  ServerState(TrainingSession& s, ServerConfig c)
      : session(s),
        config(std::move(c)),
        cap(connection_cap(config.max_connections)),
        workers(config.threads) {}

  void listen();
  void accept();
  void admit(tcp::socket socket);
  // Closes the oldest connection that has not shown the token; false when there is none.
  bool evict_one();
  void tick();
  void close_all();

  TrainingSession& session;
  ServerConfig config;
  const std::size_t cap;
  // Declared first, destroyed last: the sockets and timers below belong to it.
  asio::io_context io{1};
  tcp::acceptor acceptor{io};
  asio::steady_timer accept_retry{io};
  asio::steady_timer ticker{io};
  asio::thread_pool workers;
  asio::thread_pool stop_lane{1};
  // Open connections, oldest first: those that have not shown the token yet, and the others.
  std::list<std::shared_ptr<HttpConnection>> anonymous, trusted;
  std::size_t streams = 0;
  std::uint32_t connection_counter = 0;  // spreads the anonymous timeouts
  // The latest event as a chunk, built once per session version and shared by every stream.
  std::uint64_t event_version = 0;
  std::shared_ptr<const std::string> event_chunk;
  int bound_port = -1;
  std::atomic<bool> stopping{false};
  std::thread thread;
  bool started = false;
};

// One client connection: reads a request, answers it, and again while it is kept alive; or,
// after GET /api/events, an event stream until the client leaves.
class HttpConnection : public std::enable_shared_from_this<HttpConnection> {
 public:
  HttpConnection(ServerState& server, tcp::socket socket)
      : server_(server), socket_(std::move(socket)), deadline_(server.io) {}

  void start(std::list<std::shared_ptr<HttpConnection>>::iterator place) {
    place_ = place;
    read_head();
  }
  void close();
  bool trusted() const { return trusted_; }
  bool streaming() const { return streaming_; }
  // Event streams: sends the latest event if this stream has not had it, or a ping when due.
  void offer_event(std::uint64_t version, const std::shared_ptr<const std::string>& event);

 private:
  void arm(Clock::duration timeout);
  void read_head();
  void on_head(error_code ec);
  void read_body();
  void drain();
  void on_request();
  void answer(Response res);
  void run_on_worker(Command command);
  void start_stream();
  void watch_stream();
  void write_stream(std::shared_ptr<const std::string> bytes);
  void trust();

  ServerState& server_;
  tcp::socket socket_;
  asio::steady_timer deadline_;
  beast::flat_buffer buffer_{kBufferLimit};
  std::optional<http::request_parser<http::string_body>> parser_;
  std::list<std::shared_ptr<HttpConnection>>::iterator place_;
  std::optional<Response> early_;  // decided from the head alone: 401, or a body too large
  std::uint64_t drain_left_ = 0;
  bool keep_alive_ = false;
  bool head_only_ = false;
  Response reply_;
  std::array<char, 8192> scratch_{};
  bool trusted_ = false;  // has sent a request with the token
  bool closed_ = false;
  bool streaming_ = false;
  bool writing_ = false;
  std::uint64_t sent_version_ = 0;
  Clock::time_point last_write_ = Clock::now();
  std::shared_ptr<const std::string> out_;  // a stream write's bytes, while it is pending
};

void HttpConnection::close() {
  if (closed_) return;
  auto self = shared_from_this();  // the registry may hold the last reference
  closed_ = true;
  error_code ignored;
  deadline_.cancel();
  socket_.shutdown(tcp::socket::shutdown_both, ignored);
  socket_.close(ignored);
  if (streaming_) --server_.streams;
  (trusted_ ? server_.trusted : server_.anonymous).erase(place_);
}

// Closes the connection unless the next step comes within `timeout`.
void HttpConnection::arm(Clock::duration timeout) {
  deadline_.expires_after(timeout);
  deadline_.async_wait([self = shared_from_this()](error_code ec) {
    // A wait that expired just before it was re-armed still runs: check the expiry.
    if (!ec && !self->closed_ && self->deadline_.expiry() <= Clock::now()) self->close();
  });
}

void HttpConnection::trust() {
  if (trusted_) return;
  server_.trusted.splice(server_.trusted.end(), server_.anonymous, place_);
  trusted_ = true;
}

void HttpConnection::read_head() {
  if (trusted_) {
    arm(server_.config.idle_timeout);
  } else {
    // Spread over [1, 1.5) x anonymous_timeout, so that connections opened together do not all
    // time out together, and their clients do not all reconnect in one burst that a STOP's new
    // connection would queue behind (measured: one STOP in 96 took 98 ms under 500 idle ones).
    const auto base = std::chrono::duration_cast<std::chrono::microseconds>(server_.config.anonymous_timeout);
    const auto spread = (++server_.connection_counter * 2654435761u) % 1000u;
    arm(base + base * static_cast<long>(spread) / 2000);
  }
  parser_.emplace();
  parser_->header_limit(kHeaderLimit);
  parser_->body_limit(std::numeric_limits<std::uint64_t>::max());  // checked in on_head
  early_.reset();
  http::async_read_header(socket_, buffer_, *parser_,
                          [self = shared_from_this()](error_code ec, std::size_t) { self->on_head(ec); });
}

void HttpConnection::on_head(error_code ec) {
  if (closed_) return;
  if (ec) {
    if (!is_malformed(ec)) return close();
    keep_alive_ = false;
    head_only_ = false;
    return answer(error_response(400, "bad request"));
  }
  const auto& req = parser_->get();
  keep_alive_ = req.keep_alive();
  head_only_ = req.method() == http::verb::head;
  const RequestHead head{view(req.method_string()), view(req.target()),
                         view(req[http::field::authorization]), view(req[http::field::cookie])};
  if (tokens_equal(presented_token(head), server_.config.token)) {
    trust();
  } else {
    early_ = error_response(401, "a valid access token is needed (see the URL fido serve printed)");
  }
  const auto length = parser_->content_length();
  if (length && *length > kMaxBodyBytes) {
    if (!early_) early_ = error_response(400, body_too_large());
    drain_left_ = *length;
    // A client that waits for "100 Continue" sends no body; one too large is cut off.
    if (*length > kMaxDrainBytes || req[http::field::expect] == "100-continue") {
      keep_alive_ = false;
      return answer(std::move(*early_));
    }
    return drain();
  }
  if (parser_->is_done()) return on_request();
  if (early_ && req[http::field::expect] == "100-continue") {
    keep_alive_ = false;  // the client may or may not send the body now
    return answer(std::move(*early_));
  }
  if (req[http::field::expect] == "100-continue") {
    static const std::string kContinue = "HTTP/1.1 100 Continue\r\n\r\n";
    asio::async_write(socket_, asio::buffer(kContinue),
                      [self = shared_from_this()](error_code write_ec, std::size_t) {
                        if (write_ec) return self->close();
                        self->read_body();
                      });
    return;
  }
  read_body();
}

void HttpConnection::read_body() {
  if (closed_) return;
  parser_->body_limit(kMaxBodyBytes);  // a chunked body has no length to check in advance
  http::async_read(socket_, buffer_, *parser_, [self = shared_from_this()](error_code ec, std::size_t) {
    if (self->closed_) return;
    if (ec == http::error::body_limit) {
      self->keep_alive_ = false;
      return self->answer(self->early_ ? std::move(*self->early_) : error_response(400, body_too_large()));
    }
    if (ec && !is_malformed(ec)) return self->close();
    if (ec) {
      self->keep_alive_ = false;
      return self->answer(error_response(400, "bad request"));
    }
    self->on_request();
  });
}

// Throws away the body of a request already refused (drain_left_ bytes), then answers it.
void HttpConnection::drain() {
  if (closed_) return;
  const std::size_t buffered = static_cast<std::size_t>(
      std::min<std::uint64_t>(drain_left_, buffer_.size()));
  buffer_.consume(buffered);
  drain_left_ -= buffered;
  if (drain_left_ == 0) return answer(std::move(*early_));
  const std::size_t want = static_cast<std::size_t>(std::min<std::uint64_t>(drain_left_, scratch_.size()));
  socket_.async_read_some(asio::buffer(scratch_.data(), want),
                          [self = shared_from_this()](error_code ec, std::size_t n) {
                            if (ec || self->closed_) return self->close();
                            self->drain_left_ -= n;
                            self->drain();
                          });
}

void HttpConnection::on_request() {
  if (early_) return answer(std::move(*early_));
  const auto& req = parser_->get();
  const RequestHead head{view(req.method_string()), view(req.target()), {}, {}};
  const Route r = route(head);
  switch (r.kind) {
    case Route::Kind::not_found: return answer(error_response(404, "no such path"));
    case Route::Kind::asset: {
      Response res{http::status::ok, 11};
      // The page's own asset loads and calls then carry the token without putting it in URLs.
      res.set(http::field::set_cookie, std::string(kCookieName) + "=" + server_.config.token +
                                           "; Path=/; HttpOnly; SameSite=Strict");
      res.set(http::field::cache_control, "no-store");
      res.set("X-Content-Type-Options", "nosniff");
      res.set(http::field::content_type, std::string(r.asset->content_type));
      res.body() = std::string(r.asset->body);
      return answer(std::move(res));
    }
    case Route::Kind::status:
      return answer(json_response(200, status_to_json(server_.session.status())));
    case Route::Kind::world: {
      const auto world = server_.session.world_json();
      if (!world) return answer(error_response(404, "this robot has no world to show"));
      Response res{http::status::ok, 11};
      res.set(http::field::cache_control, "no-store");
      res.set(http::field::content_type, "application/json");
      res.body() = *world;
      return answer(std::move(res));
    }
    case Route::Kind::events:
      if (head_only_) {
        Response res{http::status::ok, 11};
        res.set(http::field::content_type, "text/event-stream");
        return answer(std::move(res));
      }
      return start_stream();
    case Route::Kind::command:
      try {
        return run_on_worker(parse_command(r.command, req.body()));
      } catch (const std::invalid_argument& e) {
        return answer(error_response(400, e.what()));
      }
  }
}

void HttpConnection::answer(Response res) {
  if (closed_) return;
  res.version(parser_ && parser_->is_header_done() ? parser_->get().version() : 11);
  res.keep_alive(keep_alive_);
  res.prepare_payload();
  if (head_only_) {
    const auto size = res.body().size();
    res.body().clear();
    res.content_length(size);
  }
  reply_ = std::move(res);
  arm(kWriteTimeout);
  http::async_write(socket_, reply_, [self = shared_from_this()](error_code ec, std::size_t) {
    if (self->closed_) return;
    if (ec || !self->keep_alive_) return self->close();
    self->read_head();
  });
}

void HttpConnection::run_on_worker(Command command) {
  deadline_.cancel();  // the session answers within its own command timeout
  auto& pool = is_stop(command) ? server_.stop_lane : server_.workers;
  asio::post(pool, [self = shared_from_this(), command = std::move(command)]() mutable {
    Response res = run_on_session(self->server_.session, command);
    // Hands the only reference back to the I/O thread, where connections are closed.
    auto& io = self->server_.io;
    asio::post(io, [self = std::move(self), res = std::move(res)]() mutable { self->answer(std::move(res)); });
  });
}

void HttpConnection::start_stream() {
  if (server_.streams >= server_.config.max_event_streams) {
    return answer(error_response(503, "too many open event streams"));
  }
  streaming_ = true;
  ++server_.streams;
  deadline_.cancel();
  std::uint64_t version = 0;
  const auto doc = server_.session.snapshot_json(&version);
  sent_version_ = version;
  auto bytes = std::make_shared<std::string>(
      "HTTP/1.1 200 OK\r\nContent-Type: text/event-stream\r\nCache-Control: no-store\r\n"
      "X-Accel-Buffering: no\r\nTransfer-Encoding: chunked\r\n\r\n");
  *bytes += chunk("event: state\ndata: " + *doc + "\n\n");
  write_stream(std::move(bytes));
  watch_stream();
}

// A stream's client sends nothing more; reading tells when it leaves.
void HttpConnection::watch_stream() {
  socket_.async_read_some(asio::buffer(scratch_), [self = shared_from_this()](error_code ec, std::size_t) {
    if (ec || self->closed_) return self->close();
    self->watch_stream();
  });
}

void HttpConnection::write_stream(std::shared_ptr<const std::string> bytes) {
  writing_ = true;
  out_ = std::move(bytes);
  last_write_ = Clock::now();
  arm(kWriteTimeout);  // a client that stops reading is closed, not buffered for
  asio::async_write(socket_, asio::buffer(*out_), [self = shared_from_this()](error_code ec, std::size_t) {
    if (self->closed_) return;
    if (ec) return self->close();
    self->writing_ = false;
    self->out_.reset();
    self->deadline_.cancel();
  });
}

void HttpConnection::offer_event(std::uint64_t version, const std::shared_ptr<const std::string>& event) {
  if (!streaming_ || writing_ || closed_) return;
  if (version != sent_version_) {
    sent_version_ = version;
    return write_stream(event);
  }
  if (Clock::now() - last_write_ >= kPingInterval) {
    static const auto kPing = std::make_shared<const std::string>(chunk(": ping\n\n"));
    write_stream(kPing);
  }
}

}  // namespace

struct HttpServer::Impl : ServerState {
  using ServerState::ServerState;
};

void ServerState::listen() {
  const tcp::endpoint endpoint = resolve(io, config.host, config.port);
  error_code ec;
  acceptor.open(endpoint.protocol(), ec);
  // SO_REUSEADDR only, never SO_REUSEPORT, which would let a second process bind the same port
  // and take over some of the robot's connections.
  if (!ec) acceptor.set_option(tcp::acceptor::reuse_address(true), ec);
  if (!ec) acceptor.bind(endpoint, ec);
  if (!ec) acceptor.listen(asio::socket_base::max_listen_connections, ec);
  if (ec) {
    throw std::runtime_error("cannot listen on " + config.host + ":" + std::to_string(config.port) +
                             " (in use, or not an address of this machine)");
  }
  bound_port = acceptor.local_endpoint().port();
}

void ServerState::accept() {
  acceptor.async_accept([this](error_code ec, tcp::socket socket) {
    if (stopping || !acceptor.is_open()) return;
    if (!ec) {
      admit(std::move(socket));
      return accept();
    }
    // Out of files (or memory): make room, or wait a little rather than spin.
    if (evict_one()) return accept();
    accept_retry.expires_after(kAcceptRetry);
    accept_retry.async_wait([this](error_code wait_ec) {
      if (!wait_ec) accept();
    });
  });
}

void ServerState::admit(tcp::socket socket) {
  error_code ignored;
  // A response written in pieces must not wait for the client's delayed ACK (Nagle's algorithm
  // cost 40 ms per kept-alive request, measured).
  socket.set_option(tcp::no_delay(true), ignored);
  if (anonymous.size() + trusted.size() >= cap && !evict_one()) {
    socket.close(ignored);  // every connection has shown the token: the newcomer waits
    return;
  }
  auto connection = std::make_shared<HttpConnection>(*this, std::move(socket));
  anonymous.push_back(connection);
  connection->start(std::prev(anonymous.end()));
}

bool ServerState::evict_one() {
  if (anonymous.empty()) return false;
  const auto oldest = anonymous.front();
  oldest->close();
  return true;
}

void ServerState::tick() {
  if (streams > 0) {
    std::uint64_t version = 0;
    const auto doc = session.snapshot_json(&version);
    if (!event_chunk || version != event_version) {
      event_chunk = std::make_shared<const std::string>(chunk("event: state\ndata: " + *doc + "\n\n"));
      event_version = version;
    }
    const std::vector<std::shared_ptr<HttpConnection>> open(trusted.begin(), trusted.end());
    for (const auto& c : open) c->offer_event(event_version, event_chunk);
  }
  ticker.expires_after(kEventInterval);
  ticker.async_wait([this](error_code ec) {
    if (!ec && !stopping) tick();
  });
}

void ServerState::close_all() {
  error_code ignored;
  acceptor.close(ignored);
  accept_retry.cancel();
  ticker.cancel();
  for (auto* list : {&anonymous, &trusted}) {
    while (!list->empty()) list->front()->close();
  }
}

HttpServer::HttpServer(TrainingSession& session, ServerConfig config) {
  config.validate();
  impl_ = std::make_unique<Impl>(session, std::move(config));
  impl_->listen();
}

HttpServer::~HttpServer() { stop(); }

int HttpServer::port() const { return impl_->bound_port; }

void HttpServer::start() {
  if (impl_->started || impl_->stopping) return;
  impl_->started = true;
  asio::post(impl_->io, [this] {
    impl_->accept();
    impl_->tick();
  });
  impl_->thread = std::thread([this] {
    // A handler that throws (out of memory) loses its connection, not the server.
    for (;;) {
      try {
        impl_->io.run();
        return;
      } catch (const std::exception&) {
      }
    }
  });
}

void HttpServer::stop() {
  if (!impl_ || impl_->stopping.exchange(true)) return;
  Impl& s = *impl_;
  if (s.started) {
    std::promise<void> closed;
    asio::post(s.io, [&] {
      s.close_all();
      closed.set_value();
    });
    closed.get_future().wait();
  } else {
    s.close_all();
  }
  // Commands under way finish (each within the session's timeout); their answers find their
  // connections closed.
  s.workers.join();
  s.stop_lane.join();
  s.io.stop();
  if (s.thread.joinable()) s.thread.join();
}

}  // namespace fido::serve
