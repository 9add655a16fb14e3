// The HTTP request fuzz target (fuzz/http_request.cpp), built into the ordinary unit tests: it runs
// over its seed corpus (fuzz/corpus/http_request/: real requests and bodies) and over every input
// that ever failed (fuzz/regressions/http_request/). docs/reliability.md reports the fuzzing runs.
#include <gtest/gtest.h>

#include <cstddef>
#include <cstdint>
#include <filesystem>

#include "support/fuzz_corpus.h"

int fido_fuzz_http_request(const std::uint8_t* data, std::size_t size);

namespace {

const std::filesystem::path kFuzz = FIDO_FUZZ_DIR;

TEST(HttpRequestFuzzTarget, HoldsOnItsSeedsAndPastFindings) {
  using fido::testing::run_fuzz_corpus;
  EXPECT_GE(run_fuzz_corpus(fido_fuzz_http_request, kFuzz / "corpus/http_request"), 17u);
  run_fuzz_corpus(fido_fuzz_http_request, kFuzz / "regressions/http_request");
}

}  // namespace
