#include "status_publisher.h"

#include <utility>

#include "status_json.h"

namespace fido::serve {

SessionStatus StatusPublisher::publish(SessionStatus status,
                                       std::shared_ptr<const std::string> world) {
  std::lock_guard lock(mutex_);
  if (world) world_ = std::move(world);
  status.version = ++version_;
  auto doc = std::make_shared<std::string>("{\"status\":");
  *doc += status_to_json(status).dump();
  *doc += ",\"world\":";
  *doc += world_ ? *world_ : std::string("null");
  *doc += "}";
  status_ = std::move(status);
  snapshot_ = std::move(doc);
  changed_.notify_all();
  return status_;
}

bool StatusPublisher::has_world() const {
  std::lock_guard lock(mutex_);
  return world_ != nullptr;
}

SessionStatus StatusPublisher::status() const {
  std::lock_guard lock(mutex_);
  return status_;
}

std::shared_ptr<const std::string> StatusPublisher::snapshot(std::uint64_t* version) const {
  std::lock_guard lock(mutex_);
  if (version) *version = version_;
  return snapshot_;
}

std::shared_ptr<const std::string> StatusPublisher::world() const {
  std::lock_guard lock(mutex_);
  return world_;
}

std::uint64_t StatusPublisher::wait_for_change(std::uint64_t seen,
                                               std::chrono::milliseconds timeout) const {
  std::unique_lock lock(mutex_);
  changed_.wait_for(lock, timeout, [&] { return version_ != seen || shut_down_; });
  return version_;
}

void StatusPublisher::mark_shut_down() {
  std::lock_guard lock(mutex_);
  shut_down_ = true;
  changed_.notify_all();
}

bool StatusPublisher::is_shut_down() const {
  std::lock_guard lock(mutex_);
  return shut_down_;
}

}  // namespace fido::serve
