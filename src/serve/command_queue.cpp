#include "command_queue.h"

#include <future>
#include <memory>
#include <stdexcept>
#include <utility>

namespace fido::serve {

void CommandQueue::call(std::function<void()> command, std::chrono::milliseconds timeout) {
  // Shared: if the caller gives up waiting, the command may still run later.
  auto done = std::make_shared<std::promise<void>>();
  std::future<void> result = done->get_future();
  {
    std::lock_guard lock(mutex_);
    if (closed_) throw std::runtime_error("the session has shut down");
    commands_.emplace_back([done, command = std::move(command)] {
      try {
        command();
        done->set_value();
      } catch (...) {
        done->set_exception(std::current_exception());
      }
    });
  }
  wake_.notify_one();
  if (result.wait_for(timeout) != std::future_status::ready) {
    throw std::runtime_error("the learner thread did not answer in time");
  }
  result.get();  // rethrows the command's exception
}

bool CommandQueue::run_queued(std::unique_lock<std::mutex>& lock) {
  while (!commands_.empty()) {
    std::function<void()> command = std::move(commands_.front());
    commands_.pop_front();
    lock.unlock();
    command();
    lock.lock();
  }
  return !closed_;
}

bool CommandQueue::serve_until(Clock::time_point deadline) {
  std::unique_lock lock(mutex_);
  while (run_queued(lock)) {
    if (Clock::now() >= deadline) return true;
    wake_.wait_until(lock, deadline, [&] { return closed_ || !commands_.empty(); });
  }
  return false;
}

bool CommandQueue::serve_pending() {
  std::unique_lock lock(mutex_);
  return run_queued(lock);
}

void CommandQueue::close() {
  {
    std::lock_guard lock(mutex_);
    closed_ = true;
  }
  wake_.notify_one();
}

}  // namespace fido::serve
