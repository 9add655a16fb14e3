// FIDO_ASSERT: the one assertion macro, for broken internal invariants (bugs), never for bad input.
//
// Active unless NDEBUG is defined, or always when FIDO_ENABLE_ASSERTS is defined. A failure calls
// the handler set with set_assert_handler(); the default aborts.
#pragma once

namespace fido {

using AssertHandler = void (*)(const char* expression, const char* file, int line);
// Installs `handler` (nullptr restores the default) and returns the previous one.
AssertHandler set_assert_handler(AssertHandler handler);
[[noreturn]] void assert_failed(const char* expression, const char* file, int line);

}  // namespace fido

#if !defined(NDEBUG) || defined(FIDO_ENABLE_ASSERTS)
#define FIDO_ASSERT(condition) \
  ((condition) ? static_cast<void>(0) : ::fido::assert_failed(#condition, __FILE__, __LINE__))
#else
#define FIDO_ASSERT(condition) static_cast<void>(0)
#endif
