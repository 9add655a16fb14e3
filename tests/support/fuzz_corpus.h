// Runs a fuzz target (fuzz/fuzz_target.h, built with FIDO_FUZZ_REGRESSION) over the inputs kept in
// the repository: its seed corpus and every input that once failed. Each input is one
// SCOPED_TRACE'd check, so a failure names its file.
#pragma once

#include <gtest/gtest.h>

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <exception>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "support/run_isolated.h"

namespace fido::testing {

using FuzzTarget = int (*)(const std::uint8_t* data, std::size_t size);

inline std::vector<std::uint8_t> read_bytes(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  return std::vector<std::uint8_t>(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

// Runs `target` on `input`; fails the test if it throws anything (a violated property throws
// fido::fuzz::PropertyViolated in this build), crashes or takes more than 10 s (where a child
// process can be forked; run_isolated.h). Returns whether it passed.
inline bool passes_fuzz_target(FuzzTarget target, const std::vector<std::uint8_t>& input,
                               const std::string& name) {
  const auto body = [&]() -> std::string {
    try {
      target(input.data(), input.size());
      return "";
    } catch (const std::exception& e) {
      return e.what();
    } catch (...) {
      return "threw something that is not a std::exception";
    }
  };
#if defined(FIDO_TEST_CAN_FORK)
  const std::string problem = run_isolated(body, 10);
#else
  const std::string problem = body();
#endif
  if (!problem.empty()) ADD_FAILURE() << name << ": " << problem;
  return problem.empty();
}

// Runs `target` on every file in `folder` (sorted by name); returns how many there were.
inline std::size_t run_fuzz_corpus(FuzzTarget target, const std::filesystem::path& folder) {
  std::vector<std::filesystem::path> files;
  if (std::filesystem::exists(folder)) {
    for (const auto& entry : std::filesystem::directory_iterator(folder)) {
      if (entry.is_regular_file()) files.push_back(entry.path());
    }
  }
  std::sort(files.begin(), files.end());
  for (const auto& file : files) passes_fuzz_target(target, read_bytes(file), file.string());
  return files.size();
}

}  // namespace fido::testing
