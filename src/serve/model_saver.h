// Writes model files on a thread of its own, so that the learner thread only pays for to_bytes().
// Writes are atomic (fido::write_model_file) and ordered: when several are queued, only the newest
// is written, and every older request counts as done with it.
#pragma once

#include <condition_variable>
#include <cstdint>
#include <filesystem>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

namespace fido::serve {

class ModelSaver {
 public:
  struct Result {
    bool ok = false;
    std::uint64_t rewards = 0;  // the model's reward count, for a successful write
    std::string error;          // for a failed one
  };

  // Removes the temporary files that writers of `file` killed mid-save left behind.
  explicit ModelSaver(std::filesystem::path file);
  // Finishes the queued write, then stops.
  ~ModelSaver();
  ModelSaver(const ModelSaver&) = delete;
  ModelSaver& operator=(const ModelSaver&) = delete;

  const std::filesystem::path& file() const { return file_; }
  // Queues `bytes` (a model with `rewards` rewards) and returns a ticket for wait().
  std::uint64_t submit(std::vector<std::uint8_t> bytes, std::uint64_t rewards);
  // Blocks until the write of `ticket` (or a newer one) finished, and returns its result.
  Result wait(std::uint64_t ticket);
  // The newest finished write's result, if any finished yet.
  std::optional<Result> last_result() const;

 private:
  void run();

  std::filesystem::path file_;
  mutable std::mutex mutex_;
  std::condition_variable changed_;
  std::vector<std::uint8_t> pending_;
  std::uint64_t pending_rewards_ = 0;
  std::uint64_t submitted_ = 0;  // tickets handed out
  std::uint64_t finished_ = 0;   // tickets done
  std::optional<Result> last_;
  bool stopping_ = false;
  std::thread thread_;
};

}  // namespace fido::serve
