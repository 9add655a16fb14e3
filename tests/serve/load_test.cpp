// Load test (issue 4): 50 concurrent clients stream events and post rewards for 10 s against a
// server on loopback. No request may fail, no reward may be lost, and the p99 reward round trip
// must stay within 10 ms.
//
// Each client does what the page does: it opens its event stream, and once the first event has
// arrived it opens its kept-alive API connection (the page's first GET /api/status) and then taps
// rewards, one every 50-150 ms, starting at its own random phase. The round trip measured is a
// reward on that open connection. Setting up the 100 connections is timed too and printed, but
// not held to the bound: when all 50 clients connect in the same instant, the last of them waits
// behind the other 99 handshakes (about 0.3 ms each on this 2-core machine, measured 20-40 ms for
// the whole burst), and that is a page loading, not a reward.
//
// Labelled `load` and run alone (RUN_SERIAL): it runs in the Release suite, not under the
// sanitizers, whose slowdown says nothing about the server, and not beside other tests, which
// would measure the machine's load rather than the server. The bound is checked on the median
// of three 10 s rounds, because one round's p99 rests on its 50 slowest requests and this machine
// has noisy neighbours.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "fido/bench/latency_stats.h"
#include "fido/rng.h"
#include "fido/serve/training_session.h"
#include "serve/loopback_server.h"

// Last: httplib.h brings in <resolv.h>, whose `_res` macro breaks Eigen's headers.
#include <httplib.h>

namespace fido::serve {
namespace {

constexpr int kClients = 50;
constexpr int kRounds = 3;
constexpr auto kDuration = std::chrono::seconds(10);
constexpr double kBoundMs = 10.0;
const std::string kToken = "load-test-token-0123456789";

using Clock = std::chrono::steady_clock;

double micros(Clock::duration d) { return std::chrono::duration<double, std::micro>(d).count(); }

struct Round {
  std::uint64_t posted = 0, failed = 0, events = 0, streams_failed = 0, rewards_counted = 0;
  bench::LatencyStats reward;   // round trips of rewards on open connections
  bench::LatencyStats connect;  // each client's first request, which opens its connection
};

// One round: 50 pages open at once, then tap rewards for kDuration.
Round run_round(TrainingSession& session, int port, std::uint64_t seed) {
  const std::uint64_t rewards_before = session.status().rewards;
  std::atomic<bool> done{false};
  std::atomic<std::uint64_t> posted{0}, failed{0}, events{0}, streams_failed{0};
  std::mutex results_mutex;
  Round round;

  std::vector<std::thread> threads;
  for (int c = 0; c < kClients; ++c) {
    // Set once this client's event stream has delivered its first event: the page is up.
    auto page_up = std::make_shared<std::atomic<bool>>(false);
    threads.emplace_back([&, page_up] {
      httplib::Client stream("127.0.0.1", port);
      stream.set_read_timeout(2, 0);
      std::string buffer;
      auto r = stream.Get(("/api/events?token=" + kToken).c_str(), [&](const char* data, std::size_t n) {
        buffer.append(data, n);
        for (std::size_t at; (at = buffer.find("\n\n")) != std::string::npos;) {
          if (buffer.compare(0, 6, "event:") == 0) {
            ++events;
            *page_up = true;
          }
          buffer.erase(0, at + 2);
        }
        return !done.load();
      });
      // Ending the stream ourselves reports as "Canceled"; anything else is a failure.
      if (!r && r.error() != httplib::Error::Canceled) ++streams_failed;
      *page_up = true;  // never leave the API thread waiting on a stream that failed
    });
    threads.emplace_back([&, c, page_up] {
      Rng rng(seed * 1000 + static_cast<std::uint64_t>(c));
      while (!*page_up && !done.load()) std::this_thread::sleep_for(std::chrono::milliseconds(1));
      httplib::Client api("127.0.0.1", port);
      api.set_bearer_token_auth(kToken.c_str());
      // As a browser's fetch does: one kept-alive connection, Nagle's algorithm off.
      api.set_keep_alive(true);
      api.set_tcp_nodelay(true);
      const auto opened = Clock::now();
      auto first = api.Get("/api/status");
      const double connect_us = micros(Clock::now() - opened);
      if (!first || first->status != 200) ++failed;
      // A person taps at their own moments: a random phase, then every 50-150 ms.
      std::this_thread::sleep_for(std::chrono::milliseconds(rng.below(150)));
      bench::LatencyStats mine;
      while (!done.load()) {
        const double reward = rng.uniform(-1.0, 1.0);
        const std::string body = "{\"reward\": " + std::to_string(reward) + "}";
        const auto start = Clock::now();
        auto r = api.Post("/api/reward", body, "application/json");
        const double us = micros(Clock::now() - start);
        if (r && r->status == 200) {
          ++posted;
          mine.add(us);
        } else {
          ++failed;
        }
        std::this_thread::sleep_for(std::chrono::milliseconds(50 + rng.below(101)));
      }
      std::lock_guard lock(results_mutex);
      round.reward.merge(mine);
      round.connect.add(connect_us);
    });
  }
  std::this_thread::sleep_for(kDuration);
  done = true;
  for (auto& t : threads) t.join();

  round.posted = posted;
  round.failed = failed;
  round.events = events;
  round.streams_failed = streams_failed;
  round.rewards_counted = session.status().rewards - rewards_before;
  return round;
}

TEST(ServeLoad, FiftyClientsStreamAndRewardForTenSeconds) {
  testing::LoopbackServer loopback(10, kToken);
  TrainingSession& session = loopback.session;

  std::vector<double> p99s;
  for (int r = 0; r < kRounds; ++r) {
    const Round round = run_round(session, loopback.port(), static_cast<std::uint64_t>(r + 1));
    ASSERT_GT(round.reward.count(), 0u);
    const double p99 = round.reward.quantile_us(0.99) / 1000.0;
    p99s.push_back(p99);
    std::printf("load round %d: %d clients, %llu rewards (%llu failed), %llu events; reward round "
                "trip p50 %.2f ms, p99 %.2f ms, max %.2f ms; opening a connection p50 %.2f ms, "
                "max %.2f ms\n",
                r + 1, kClients, static_cast<unsigned long long>(round.posted),
                static_cast<unsigned long long>(round.failed),
                static_cast<unsigned long long>(round.events),
                round.reward.quantile_us(0.5) / 1000.0, p99,
                round.reward.max_us() / 1000.0, round.connect.quantile_us(0.5) / 1000.0,
                round.connect.max_us() / 1000.0);
    EXPECT_EQ(round.failed, 0u) << "round " << r + 1;
    EXPECT_EQ(round.streams_failed, 0u) << "round " << r + 1;
    EXPECT_EQ(round.rewards_counted, round.posted) << "round " << r + 1 << ": rewards were lost";
    EXPECT_GT(round.events, static_cast<std::uint64_t>(kClients) * 10)
        << "round " << r + 1 << ": streams saw no updates";
  }
  std::sort(p99s.begin(), p99s.end());
  const double median_p99 = p99s[p99s.size() / 2];
  std::printf("load: median p99 reward round trip over %d rounds %.2f ms (bound %.0f ms)\n",
              kRounds, median_p99, kBoundMs);
  EXPECT_LE(median_p99, kBoundMs);
}

}  // namespace
}  // namespace fido::serve
