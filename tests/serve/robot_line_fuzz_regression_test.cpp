// The robot protocol fuzz target (fuzz/robot_line.cpp), built into the ordinary unit tests: it runs
// over its seed corpus (fuzz/corpus/robot_line/: hellos and sense lines, good and bad) and over
// every input that ever failed (fuzz/regressions/robot_line/). docs/reliability.md reports the
// fuzzing runs.
#include <gtest/gtest.h>

#include <cstddef>
#include <cstdint>
#include <filesystem>

#include "support/fuzz_corpus.h"

int fido_fuzz_robot_line(const std::uint8_t* data, std::size_t size);

namespace {

const std::filesystem::path kFuzz = FIDO_FUZZ_DIR;

TEST(RobotLineFuzzTarget, HoldsOnItsSeedsAndPastFindings) {
  using fido::testing::run_fuzz_corpus;
  EXPECT_GE(run_fuzz_corpus(fido_fuzz_robot_line, kFuzz / "corpus/robot_line"), 5u);
  run_fuzz_corpus(fido_fuzz_robot_line, kFuzz / "regressions/robot_line");
}

}  // namespace
