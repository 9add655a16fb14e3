#include "fido/assert.h"

#include <cstdlib>

namespace fido {
namespace {
AssertHandler g_handler = nullptr;  // set by the application, never by the library
}  // namespace

AssertHandler set_assert_handler(AssertHandler handler) {
  AssertHandler previous = g_handler;
  g_handler = handler;
  return previous;
}

void assert_failed(const char* expression, const char* file, int line) {
  if (g_handler != nullptr) g_handler(expression, file, line);
  std::abort();
}

}  // namespace fido
