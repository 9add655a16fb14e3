// The entry point and failure channel shared by every fuzz target (fuzz/CMakeLists.txt).
//
// A target is written once, as FIDO_FUZZ_TARGET(name) { ... }. The fuzz build (clang, libFuzzer,
// ASan, UBSan) makes it LLVMFuzzerTestOneInput; a unit test built with FIDO_FUZZ_REGRESSION gets
// it as `int fido_fuzz_<name>(const std::uint8_t*, std::size_t)` and runs it on the seed corpus
// and on every input that once failed (fuzz/regressions/<name>/), so that each finding stays a
// regression test of the ordinary build.
//
// Inside a target, FIDO_FUZZ_CHECK(property) states what must hold for every input: a violation
// aborts the fuzzer (which saves the input) and fails the regression test. A crash, a sanitizer
// report, an exception that escapes the target and a hang are findings too.
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <stdexcept>
#include <string>

namespace fido::fuzz {

// What the regression runner catches when a property fails.
class PropertyViolated : public std::logic_error {
 public:
  using std::logic_error::logic_error;
};

[[noreturn]] inline void property_violated(const char* what, const char* file, int line) {
  const std::string message = std::string(file) + ":" + std::to_string(line) + ": " + what;
#if defined(FIDO_FUZZ_REGRESSION)
  throw PropertyViolated(message);
#else
  std::fprintf(stderr, "fuzz property violated: %s\n", message.c_str());
  std::abort();
#endif
}

}  // namespace fido::fuzz

#define FIDO_FUZZ_CHECK(property)                                             \
  do {                                                                        \
    if (!(property)) ::fido::fuzz::property_violated(#property, __FILE__, __LINE__); \
  } while (false)

#if defined(FIDO_FUZZ_REGRESSION)
#define FIDO_FUZZ_TARGET(name) int fido_fuzz_##name(const std::uint8_t* data, std::size_t size)
#else
#define FIDO_FUZZ_TARGET(name) \
  extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size)
#endif
