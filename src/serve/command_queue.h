// The training session's command queue: callers on any thread queue commands, and the learner
// thread runs them between control steps, so that only that thread touches the learner and the
// robot. A caller blocks until its command ran (or a timeout passes) and gets its exception.
#pragma once

#include <chrono>
#include <condition_variable>
#include <deque>
#include <functional>
#include <mutex>

namespace fido::serve {

class CommandQueue {
 public:
  using Clock = std::chrono::steady_clock;

  // Queues `command` and waits until the learner thread ran it; rethrows what it threw. Throws
  // std::runtime_error after close(), or when it did not run within `timeout` (it may still run
  // later).
  void call(std::function<void()> command, std::chrono::milliseconds timeout);

  // The learner thread: runs every queued command, then waits until `deadline`, a new command or
  // close(). Returns false once closed (after running what was queued before).
  bool serve_until(Clock::time_point deadline);
  // Runs what is queued, without waiting; false once closed.
  bool serve_pending();
  // Refuses new commands and wakes the learner thread.
  void close();

 private:
  bool run_queued(std::unique_lock<std::mutex>& lock);

  std::mutex mutex_;
  std::condition_variable wake_;
  std::deque<std::function<void()>> commands_;
  bool closed_ = false;
};

}  // namespace fido::serve
