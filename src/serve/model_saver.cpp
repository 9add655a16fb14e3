#include "model_saver.h"

#include <signal.h>
#include <unistd.h>

#include <cerrno>
#include <exception>
#include <string>
#include <system_error>
#include <utility>

#include "fido/model_file.h"

namespace fido::serve {
namespace {

// fido::write_model_file names its temporary file "<file>.tmp-<pid>-<n>" (only once it is complete,
// where the file system allows). A writer killed between that and the rename leaves it behind:
// remove those whose process is gone.
void remove_stale_temporaries(const std::filesystem::path& file) {
  const std::filesystem::path folder = file.has_parent_path() ? file.parent_path() : ".";
  const std::string prefix = file.filename().string() + ".tmp-";
  std::error_code ec;
  for (auto it = std::filesystem::directory_iterator(folder, ec);
       !ec && it != std::filesystem::directory_iterator(); it.increment(ec)) {
    const std::string name = it->path().filename().string();
    if (name.rfind(prefix, 0) != 0) continue;
    const std::size_t dash = name.find('-', prefix.size());
    if (dash == std::string::npos || dash == prefix.size()) continue;
    const std::string digits = name.substr(prefix.size(), dash - prefix.size());
    if (digits.find_first_not_of("0123456789") != std::string::npos || digits.size() > 9) continue;
    const auto pid = static_cast<pid_t>(std::stol(digits));
    if (pid == ::getpid() || ::kill(pid, 0) == 0 || errno != ESRCH) continue;  // may be at work
    std::error_code ignored;
    std::filesystem::remove(it->path(), ignored);
  }
}

}  // namespace

ModelSaver::ModelSaver(std::filesystem::path file) : file_(std::move(file)) {
  remove_stale_temporaries(file_);
  thread_ = std::thread([this] { run(); });
}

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
