// TempDir: a fresh, empty folder under the system's temp dir, named after the running test and
// removed with everything in it at the end.
#pragma once

#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <string>
#include <system_error>
#include <vector>

namespace fido::testing {

class TempDir {
 public:
  TempDir() {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    std::string base = std::string("fido_test_") + info->test_suite_name() + "_" + info->name();
    std::replace(base.begin(), base.end(), '/', '_');
    const auto stamp = std::chrono::steady_clock::now().time_since_epoch().count();
    for (int i = 0;; ++i) {
      path_ = std::filesystem::temp_directory_path() /
              (base + "_" + std::to_string(stamp) + "_" + std::to_string(i));
      if (std::filesystem::create_directory(path_)) break;  // false when it exists: try the next
    }
  }
  ~TempDir() {
    std::error_code ignored;
    std::filesystem::remove_all(path_, ignored);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;

  const std::filesystem::path& path() const { return path_; }
  std::filesystem::path operator/(const char* name) const { return path_ / name; }
  // The names in the folder, sorted.
  std::vector<std::string> entries() const {
    std::vector<std::string> names;
    for (const auto& e : std::filesystem::directory_iterator(path_)) {
      names.push_back(e.path().filename().string());
    }
    std::sort(names.begin(), names.end());
    return names;
  }

 private:
  std::filesystem::path path_;
};

}  // namespace fido::testing
