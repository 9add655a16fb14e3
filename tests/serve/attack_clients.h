// Hostile clients for the STOP-under-attack test (issue 14): clients without the token that hold
// connections open, or flood the server with requests. Each reopens a connection as soon as the
// server drops it. They send traffic to 127.0.0.1 only, and stop when destroyed (POSIX only).
#pragma once

#include <arpa/inet.h>
#include <fcntl.h>
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <sys/epoll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <chrono>
#include <cstdint>
#include <string>
#include <thread>
#include <vector>

namespace fido::serve::testing {

// A non-blocking TCP connection attempt to 127.0.0.1:port; -1 when no socket could be made.
inline int connect_loopback(int port, bool blocking) {
  const int fd = ::socket(AF_INET, SOCK_STREAM | SOCK_CLOEXEC | (blocking ? 0 : SOCK_NONBLOCK), 0);
  if (fd < 0) return -1;
  sockaddr_in address{};
  address.sin_family = AF_INET;
  address.sin_port = htons(static_cast<std::uint16_t>(port));
  address.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  if (::connect(fd, reinterpret_cast<const sockaddr*>(&address), sizeof address) != 0 &&
      errno != EINPROGRESS) {
    ::close(fd);
    return -1;
  }
  return fd;
}

// Holds `count` connections open, each doing one thing, on one thread of its own (epoll).
class ConnectionHolder {
 public:
  enum class Kind {
    idle,          // connects and sends nothing
    slowloris,     // sends half a request, then one more header line every second, never the end
    event_stream,  // asks for the event stream (without the token) and keeps reading
  };

  ConnectionHolder(int port, Kind kind, int count) : port_(port), kind_(kind), count_(count) {
    thread_ = std::thread([this] { run(); });
  }
  ~ConnectionHolder() {
    done_ = true;
    thread_.join();
  }
  ConnectionHolder(const ConnectionHolder&) = delete;
  ConnectionHolder& operator=(const ConnectionHolder&) = delete;

  // Connections established and not yet dropped by the server.
  int open_now() const { return open_; }
  // Connections the server dropped (or refused) that were opened again.
  std::uint64_t reopened() const { return reopened_; }
  // Waits up to `timeout` until all `count` connections are open; returns whether they are.
  bool wait_until_open(std::chrono::milliseconds timeout) const {
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    while (open_ < count_ && std::chrono::steady_clock::now() < deadline) {
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    return open_ >= count_;
  }

 private:
  struct Slot {
    int fd = -1;
    bool connected = false;
  };

  void run() {
    epoll_ = ::epoll_create1(EPOLL_CLOEXEC);
    std::vector<Slot> slots(static_cast<std::size_t>(count_));
    for (std::size_t i = 0; i < slots.size(); ++i) open_slot(slots, i);
    auto next_drip = std::chrono::steady_clock::now() + std::chrono::seconds(1);
    std::vector<epoll_event> events(256);
    while (!done_) {
      const int n = ::epoll_wait(epoll_, events.data(), static_cast<int>(events.size()), 20);
      for (int e = 0; e < n; ++e) handle(slots, events[static_cast<std::size_t>(e)]);
      for (std::size_t i = 0; i < slots.size(); ++i) {
        if (slots[i].fd < 0) open_slot(slots, i);  // a connect that failed at once: retry
      }
      if (kind_ == Kind::slowloris && std::chrono::steady_clock::now() >= next_drip) {
        next_drip += std::chrono::seconds(1);
        for (std::size_t i = 0; i < slots.size(); ++i) {
          if (slots[i].connected && !send_all(slots[i].fd, "X-Drip: 1\r\n")) reopen(slots, i);
        }
      }
    }
    for (Slot& s : slots) {
      if (s.fd >= 0) ::close(s.fd);
    }
    ::close(epoll_);
  }

  void handle(std::vector<Slot>& slots, const epoll_event& event) {
    const std::size_t i = event.data.u64;
    Slot& s = slots[i];
    if (s.fd < 0) return;
    if (!s.connected) {
      int error = 0;
      socklen_t size = sizeof error;
      ::getsockopt(s.fd, SOL_SOCKET, SO_ERROR, &error, &size);
      if (error != 0 || (event.events & (EPOLLERR | EPOLLHUP))) return reopen(slots, i);
      s.connected = true;
      ++open_;
      epoll_event watch{};
      watch.events = EPOLLIN | EPOLLRDHUP;
      watch.data.u64 = i;
      ::epoll_ctl(epoll_, EPOLL_CTL_MOD, s.fd, &watch);
      if (!send_all(s.fd, first_bytes())) reopen(slots, i);
      return;
    }
    // Readable: an answer to discard, or the server closing.
    char buffer[4096];
    for (;;) {
      const ssize_t got = ::recv(s.fd, buffer, sizeof buffer, 0);
      if (got > 0) continue;
      if (got < 0 && (errno == EAGAIN || errno == EWOULDBLOCK)) break;
      return reopen(slots, i);
    }
    if (event.events & (EPOLLERR | EPOLLHUP)) reopen(slots, i);
  }

  std::string first_bytes() const {
    switch (kind_) {
      case Kind::idle: return {};
      case Kind::slowloris: return "GET /api/status HTTP/1.1\r\nHost: 127.0.0.1\r\n";
      case Kind::event_stream:
        return "GET /api/events HTTP/1.1\r\nHost: 127.0.0.1\r\nAccept: text/event-stream\r\n\r\n";
    }
    return {};
  }

  static bool send_all(int fd, const std::string& bytes) {
    std::size_t sent = 0;
    while (sent < bytes.size()) {
      const ssize_t n = ::send(fd, bytes.data() + sent, bytes.size() - sent, MSG_NOSIGNAL);
      if (n <= 0) return false;
      sent += static_cast<std::size_t>(n);
    }
    return true;
  }

  void open_slot(std::vector<Slot>& slots, std::size_t i) {
    Slot& s = slots[i];
    s.connected = false;
    s.fd = connect_loopback(port_, /*blocking=*/false);
    if (s.fd < 0) return;
    epoll_event watch{};
    watch.events = EPOLLOUT;
    watch.data.u64 = i;
    ::epoll_ctl(epoll_, EPOLL_CTL_ADD, s.fd, &watch);
  }

  void reopen(std::vector<Slot>& slots, std::size_t i) {
    Slot& s = slots[i];
    if (s.connected) --open_;
    ::close(s.fd);
    s.fd = -1;
    ++reopened_;
    if (!done_) open_slot(slots, i);
  }

  const int port_;
  const Kind kind_;
  const int count_;
  int epoll_ = -1;
  std::atomic<bool> done_{false};
  std::atomic<int> open_{0};
  std::atomic<std::uint64_t> reopened_{0};
  std::thread thread_;
};

// Sends requests without the token as fast as the server answers them, on `threads` threads:
// half keep their connection alive, half open a new one for every request.
class RequestFlood {
 public:
  RequestFlood(int port, int threads) : port_(port) {
    for (int t = 0; t < threads; ++t) threads_.emplace_back([this, t] { run(t % 2 == 1); });
  }
  ~RequestFlood() {
    done_ = true;
    for (std::thread& t : threads_) t.join();
  }
  RequestFlood(const RequestFlood&) = delete;
  RequestFlood& operator=(const RequestFlood&) = delete;

  // Requests answered (with anything) so far.
  std::uint64_t answered() const { return answered_; }

 private:
  void run(bool new_connection_each_time) {
    const std::string request = std::string("GET /api/status HTTP/1.1\r\nHost: 127.0.0.1\r\n") +
                                (new_connection_each_time ? "Connection: close\r\n" : "") +
                                "\r\n";
    int fd = -1;
    std::string reply;
    char buffer[4096];
    while (!done_) {
      if (fd < 0) fd = connect_loopback(port_, /*blocking=*/true);
      if (fd < 0) continue;
      timeval timeout{0, 200000};  // so that the flood notices done_ even when nothing answers
      ::setsockopt(fd, SOL_SOCKET, SO_RCVTIMEO, &timeout, sizeof timeout);
      bool alive = ::send(fd, request.data(), request.size(), MSG_NOSIGNAL) ==
                   static_cast<ssize_t>(request.size());
      reply.clear();
      while (alive && !done_ && !complete(reply)) {
        const ssize_t got = ::recv(fd, buffer, sizeof buffer, 0);
        if (got <= 0) {
          alive = false;
        } else {
          reply.append(buffer, static_cast<std::size_t>(got));
        }
      }
      if (complete(reply)) ++answered_;
      if (!alive || new_connection_each_time) {
        ::close(fd);
        fd = -1;
      }
    }
    if (fd >= 0) ::close(fd);
  }

  // Whether `reply` holds a whole response with a Content-Length body.
  static bool complete(const std::string& reply) {
    const std::size_t end = reply.find("\r\n\r\n");
    if (end == std::string::npos) return false;
    const std::size_t at = reply.find("Content-Length: ");
    if (at == std::string::npos || at > end) return true;
    const std::size_t length = std::stoul(reply.substr(at + 16));
    return reply.size() >= end + 4 + length;
  }

  const int port_;
  std::atomic<bool> done_{false};
  std::atomic<std::uint64_t> answered_{0};
  std::vector<std::thread> threads_;
};

}  // namespace fido::serve::testing
