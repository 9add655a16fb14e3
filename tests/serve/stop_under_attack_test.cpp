// STOP under attack (issue 14, part 3): while a client without the token attacks the server, the
// token holder's STOP (POST /api/mode paused) must take effect within 100 ms at p99, GET
// /api/status must answer within 100 ms at p99, and the rewards of 5 honest clients are not lost.
//
// The attacks, one after another, each kept up by reopening every connection the server drops:
//   - 500 idle TCP connections;
//   - 200 half-sent requests (slowloris: one more header line a second, never the end);
//   - 50 event streams asked for without the token;
//   - a flood of requests without the token for 10 s (4 threads, half of them on a new
//     connection for every request).
// Throughout, 5 honest clients do what the page does: an event stream, a kept-alive API
// connection, a reward every 50-150 ms. The token holder probes every 50 ms on a new connection
// (a phone that reconnects): STOP, then GET /api/status on that connection, then back to train.
// The round trips include opening the connection.
//
// Labelled `load` and run alone (RUN_SERIAL), like the load test: it measures latency. The bounds
// are checked on the median over three rounds of each round's p99.
#include <gtest/gtest.h>
#include <sys/resource.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <functional>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "fido/bench/latency_stats.h"
#include "fido/rng.h"
#include "fido/serve/training_session.h"
#include "serve/attack_clients.h"
#include "serve/loopback_server.h"

// Last: httplib.h brings in <resolv.h>, whose `_res` macro breaks Eigen's headers.
#include <httplib.h>

namespace fido::serve {
namespace {

using Clock = std::chrono::steady_clock;
using testing::ConnectionHolder;
using testing::RequestFlood;

constexpr int kRounds = 3;
constexpr int kHonestClients = 5;
constexpr double kBoundMs = 100.0;
constexpr auto kHoldAttackFor = std::chrono::seconds(5);
constexpr auto kFloodFor = std::chrono::seconds(10);
constexpr auto kProbeEvery = std::chrono::milliseconds(50);
// A probe that gets no answer counts as this slow (and fails the bound).
constexpr int kProbeTimeoutS = 3;
const std::string kToken = "attack-test-token-0123456789";

double millis(Clock::duration d) { return std::chrono::duration<double, std::milli>(d).count(); }

struct Probes {
  bench::LatencyStats stop, status;  // round trips in microseconds
  int failed = 0;
};

// The token holder: STOP, status, back to train, every kProbeEvery until `done`.
Probes probe_until(int port, const std::atomic<bool>& done) {
  Probes probes;
  const double timeout_us = kProbeTimeoutS * 1e6;
  while (!done) {
    httplib::Client phone("127.0.0.1", port);
    phone.set_bearer_token_auth(kToken.c_str());
    phone.set_connection_timeout(kProbeTimeoutS, 0);
    phone.set_read_timeout(kProbeTimeoutS, 0);
    phone.set_write_timeout(kProbeTimeoutS, 0);
    phone.set_keep_alive(true);
    phone.set_tcp_nodelay(true);
    auto start = Clock::now();
    auto stop = phone.Post("/api/mode", R"({"mode": "paused"})", "application/json");
    const bool stopped = stop && stop->status == 200 &&
                         stop->body.find("\"mode\":\"paused\"") != std::string::npos;
    probes.stop.add(stopped ? millis(Clock::now() - start) * 1000.0 : timeout_us);
    start = Clock::now();
    auto status = phone.Get("/api/status");
    const bool answered = status && status->status == 200;
    probes.status.add(answered ? millis(Clock::now() - start) * 1000.0 : timeout_us);
    if (!stopped || !answered) ++probes.failed;
    phone.Post("/api/mode", R"({"mode": "train"})", "application/json");
    std::this_thread::sleep_for(kProbeEvery);
  }
  return probes;
}

// The 5 honest clients, each with its event stream and its kept-alive API connection.
class HonestClients {
 public:
  HonestClients(int port, std::uint64_t seed) {
    for (int c = 0; c < kHonestClients; ++c) {
      threads_.emplace_back([this, port] { stream(port); });
      threads_.emplace_back([this, port, seed, c] { tap(port, seed * 100 + static_cast<std::uint64_t>(c)); });
    }
  }
  ~HonestClients() { finish(); }
  void finish() {
    done_ = true;
    for (std::thread& t : threads_) {
      if (t.joinable()) t.join();
    }
  }
  std::uint64_t acknowledged() const { return acknowledged_; }
  std::uint64_t refused() const { return refused_; }  // 409: paused by a probe's STOP
  std::uint64_t failed() const { return failed_; }
  std::uint64_t events() const { return events_; }

 private:
  void stream(int port) {
    httplib::Client events("127.0.0.1", port);
    events.set_read_timeout(20, 0);
    std::string buffer;
    while (!done_) {
      events.Get(("/api/events?token=" + kToken).c_str(), [&](const char* data, std::size_t n) {
        buffer.append(data, n);
        for (std::size_t at; (at = buffer.find("\n\n")) != std::string::npos;) {
          if (buffer.compare(0, 6, "event:") == 0) ++events_;
          buffer.erase(0, at + 2);
        }
        return !done_.load();
      });
    }
  }
  void tap(int port, std::uint64_t seed) {
    Rng rng(seed);
    httplib::Client api("127.0.0.1", port);
    api.set_bearer_token_auth(kToken.c_str());
    api.set_keep_alive(true);
    api.set_tcp_nodelay(true);
    api.set_read_timeout(10, 0);
    std::this_thread::sleep_for(std::chrono::milliseconds(rng.below(150)));
    while (!done_) {
      const std::string body = "{\"reward\": " + std::to_string(rng.uniform(-1.0, 1.0)) + "}";
      auto r = api.Post("/api/reward", body, "application/json");
      if (r && r->status == 200) {
        ++acknowledged_;
      } else if (r && r->status == 409) {
        ++refused_;
      } else {
        ++failed_;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(50 + rng.below(101)));
    }
  }

  std::atomic<bool> done_{false};
  std::atomic<std::uint64_t> acknowledged_{0}, refused_{0}, failed_{0}, events_{0};
  std::vector<std::thread> threads_;
};

// An attack under way: it stops when destroyed; describe() says how it went.
struct Running {
  std::shared_ptr<void> attacker;
  std::function<std::string()> describe;
};

struct Attack {
  const char* name;
  std::function<Running(int port)> start;
  Clock::duration duration;
};

std::vector<Attack> attacks() {
  auto holder = [](ConnectionHolder::Kind kind, int count) {
    return [kind, count](int port) {
      auto h = std::make_shared<ConnectionHolder>(port, kind, count);
      if (!h->wait_until_open(std::chrono::seconds(5))) {
        ADD_FAILURE() << "only " << h->open_now() << " of " << count << " attack connections opened";
      }
      return Running{h, [h] {
                       return std::to_string(h->open_now()) + " attack connections open at the end, " +
                              std::to_string(h->reopened()) + " reopened";
                     }};
    };
  };
  return {
      {"500 idle connections", holder(ConnectionHolder::Kind::idle, 500), kHoldAttackFor},
      {"200 slowloris requests", holder(ConnectionHolder::Kind::slowloris, 200), kHoldAttackFor},
      {"50 event streams", holder(ConnectionHolder::Kind::event_stream, 50), kHoldAttackFor},
      {"request flood",
       [](int port) {
         auto f = std::make_shared<RequestFlood>(port, 4);
         return Running{f, [f] { return std::to_string(f->answered()) + " flood requests answered"; }};
       },
       kFloodFor},
  };
}

// The attackers' and the server's connections share this process: 1500 and more open files.
void allow_open_files(rlim_t wanted) {
  rlimit limit{};
  if (::getrlimit(RLIMIT_NOFILE, &limit) != 0 || limit.rlim_cur >= wanted) return;
  limit.rlim_cur = std::min(wanted, limit.rlim_max);
  ::setrlimit(RLIMIT_NOFILE, &limit);
}

TEST(StopUnderAttack, StopAndStatusAnswerWithin100msAndNoRewardIsLost) {
  allow_open_files(4096);
  // Fast enough that the robot has acted again, and can be rewarded, soon after each probe's
  // STOP and return to train (a reward applies to an action taken after the mode change).
  testing::LoopbackServer loopback(50, kToken);
  TrainingSession& session = loopback.session;
  const int port = loopback.port();

  const std::vector<Attack> all = attacks();
  std::vector<std::vector<double>> stop_p99(all.size()), status_p99(all.size());
  for (int round = 1; round <= kRounds; ++round) {
    const std::uint64_t rewards_before = session.status().rewards;
    HonestClients honest(port, static_cast<std::uint64_t>(round));
    std::this_thread::sleep_for(std::chrono::milliseconds(300));
    for (std::size_t a = 0; a < all.size(); ++a) {
      Running attack = all[a].start(port);
      std::atomic<bool> done{false};
      Probes probes;
      std::thread prober([&] { probes = probe_until(port, done); });
      std::this_thread::sleep_for(all[a].duration);
      done = true;
      prober.join();
      const std::string extra = ", " + attack.describe();
      attack = {};
      stop_p99[a].push_back(probes.stop.quantile_us(0.99) / 1000.0);
      status_p99[a].push_back(probes.status.quantile_us(0.99) / 1000.0);
      std::printf("round %d, %s: %llu probes (%d failed); STOP p50 %.2f ms, p99 %.2f ms, max %.2f "
                  "ms; status p50 %.2f ms, p99 %.2f ms, max %.2f ms%s\n",
                  round, all[a].name, static_cast<unsigned long long>(probes.stop.count()),
                  probes.failed, probes.stop.quantile_us(0.5) / 1000.0, stop_p99[a].back(),
                  probes.stop.max_us() / 1000.0, probes.status.quantile_us(0.5) / 1000.0,
                  status_p99[a].back(), probes.status.max_us() / 1000.0, extra.c_str());
      std::fflush(stdout);
      EXPECT_GT(probes.stop.count(), 10u) << all[a].name;
    }
    honest.finish();
    const std::uint64_t counted = session.status().rewards - rewards_before;
    std::printf("round %d: honest clients: %llu rewards acknowledged, %llu counted, %llu refused "
                "while paused, %llu failed, %llu events\n",
                round, static_cast<unsigned long long>(honest.acknowledged()),
                static_cast<unsigned long long>(counted),
                static_cast<unsigned long long>(honest.refused()),
                static_cast<unsigned long long>(honest.failed()),
                static_cast<unsigned long long>(honest.events()));
    EXPECT_EQ(honest.failed(), 0u) << "round " << round;
    EXPECT_EQ(counted, honest.acknowledged()) << "round " << round << ": rewards were lost";
    EXPECT_GT(honest.acknowledged(), 100u) << "round " << round;
    EXPECT_GT(honest.events(), 100u) << "round " << round;
  }
  for (std::size_t a = 0; a < all.size(); ++a) {
    auto median = [](std::vector<double> v) {
      std::sort(v.begin(), v.end());
      return v[v.size() / 2];
    };
    const double stop = median(stop_p99[a]), status = median(status_p99[a]);
    std::printf("%s: median over %d rounds of p99: STOP %.2f ms, status %.2f ms (bound %.0f ms)\n",
                all[a].name, kRounds, stop, status, kBoundMs);
    EXPECT_LE(stop, kBoundMs) << all[a].name;
    EXPECT_LE(status, kBoundMs) << all[a].name;
  }
}

}  // namespace
}  // namespace fido::serve
