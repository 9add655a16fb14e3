#include "model_saver.h"

#include <exception>
#include <utility>

#include "fido/model_file.h"

namespace fido::serve {

ModelSaver::ModelSaver(std::filesystem::path file)
    : file_(std::move(file)), thread_([this] { run(); }) {}

ModelSaver::~ModelSaver() {
  {
    std::lock_guard lock(mutex_);
    stopping_ = true;
  }
  changed_.notify_all();
  thread_.join();
}

std::uint64_t ModelSaver::submit(std::vector<std::uint8_t> bytes, std::uint64_t rewards) {
  std::uint64_t ticket;
  {
    std::lock_guard lock(mutex_);
    pending_ = std::move(bytes);
    pending_rewards_ = rewards;
    ticket = ++submitted_;
  }
  changed_.notify_all();
  return ticket;
}

ModelSaver::Result ModelSaver::wait(std::uint64_t ticket) {
  std::unique_lock lock(mutex_);
  changed_.wait(lock, [&] { return finished_ >= ticket; });
  return *last_;
}

std::optional<ModelSaver::Result> ModelSaver::last_result() const {
  std::lock_guard lock(mutex_);
  return last_;
}

void ModelSaver::run() {
  std::unique_lock lock(mutex_);
  for (;;) {
    changed_.wait(lock, [&] { return stopping_ || finished_ < submitted_; });
    if (finished_ == submitted_) return;  // stopping, nothing left to write
    const std::vector<std::uint8_t> bytes = std::move(pending_);
    const std::uint64_t rewards = pending_rewards_;
    const std::uint64_t ticket = submitted_;
    lock.unlock();
    Result result;
    try {
      write_model_file(file_, bytes);
      result = {true, rewards, {}};
    } catch (const std::exception& e) {
      result = {false, 0, e.what()};
    }
    lock.lock();
    last_ = std::move(result);
    finished_ = ticket;
    changed_.notify_all();
  }
}

}  // namespace fido::serve
