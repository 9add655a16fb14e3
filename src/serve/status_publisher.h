// What readers of a training session see: the latest status, and the {"status", "world"} JSON
// document the event stream and GET /api/status send (docs/protocol.md), built once per change
// on the learner thread and shared by every reader. Readers on any thread; one writer.
#pragma once

#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <memory>
#include <mutex>
#include <string>

#include "fido/serve/training_session.h"

namespace fido::serve {

class StatusPublisher {
 public:
  // Publishes `status` (its version is set here) and, when given, a new world snapshot (JSON);
  // nullptr keeps the last one. Wakes every wait_for_change(). Returns the status published.
  SessionStatus publish(SessionStatus status, std::shared_ptr<const std::string> world);
  // Whether a world snapshot was ever published.
  bool has_world() const;

  SessionStatus status() const;
  std::shared_ptr<const std::string> snapshot(std::uint64_t* version) const;
  std::shared_ptr<const std::string> world() const;
  std::uint64_t wait_for_change(std::uint64_t seen, std::chrono::milliseconds timeout) const;

  // The session ended: wakes every waiter for good.
  void mark_shut_down();
  bool is_shut_down() const;

 private:
  mutable std::mutex mutex_;
  mutable std::condition_variable changed_;
  SessionStatus status_;
  std::shared_ptr<const std::string> snapshot_;
  std::shared_ptr<const std::string> world_;
  std::uint64_t version_ = 0;
  bool shut_down_ = false;
};

}  // namespace fido::serve
