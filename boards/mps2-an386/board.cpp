#include "board.h"

#include <cerrno>
#include <cstdio>
#include <cstdint>

extern "C" {
extern char __heap_start[], __heap_limit[];
void* __wrap__sbrk(std::ptrdiff_t increment);
}

namespace board {
namespace {

// CMSDK APB TIMER0 (ARM DDI0479C, 3.4): CTRL, VALUE, RELOAD.
struct CmsdkTimer {
  volatile std::uint32_t ctrl, value, reload, intstatus;
};
CmsdkTimer& timer0() { return *reinterpret_cast<CmsdkTimer*>(0x40000000u); }
// 25 MHz peripheral clock at 1 ns per instruction (`-icount shift=0`).
constexpr std::uint64_t kInstructionsPerTick = 40;

char* heap_break = __heap_start;
std::size_t heap_cap = static_cast<std::size_t>(__heap_limit - __heap_start);

}  // namespace

void start_instruction_counter() {
  CmsdkTimer& t = timer0();
  t.ctrl = 0;
  t.reload = 0xFFFFFFFFu;
  t.value = 0xFFFFFFFFu;
  t.ctrl = 1;  // enable, no interrupt, internal clock
}

std::uint64_t instructions() {
  return static_cast<std::uint64_t>(0xFFFFFFFFu - timer0().value) * kInstructionsPerTick;
}

void set_heap_limit(std::size_t bytes) {
  const std::size_t capacity = heap_capacity();
  heap_cap = bytes < capacity ? bytes : capacity;
}

std::size_t heap_high_water() { return static_cast<std::size_t>(heap_break - __heap_start); }

std::size_t heap_capacity() { return static_cast<std::size_t>(__heap_limit - __heap_start); }

void exit_with(int status) {
  std::fflush(stdout);
  std::fflush(stderr);
  // SYS_EXIT_EXTENDED (0x20) with {ADP_Stopped_ApplicationExit, status}: QEMU exits with
  // `status`. Plain SYS_EXIT on A32/T32 cannot carry a status.
  const std::uint32_t block[2] = {0x20026u, static_cast<std::uint32_t>(status)};
  register std::uintptr_t r0 __asm("r0") = 0x20;
  register const std::uint32_t* r1 __asm("r1") = block;
  __asm volatile("bkpt 0xAB" : "+r"(r0) : "r"(r1) : "memory");
  for (;;) {
  }
}

}  // namespace board

// Linked with -Wl,--wrap=_sbrk: every heap growth of newlib's malloc comes here. The heap grows
// from the end of .bss, never into the stack, and never past the limit set above.
void* __wrap__sbrk(std::ptrdiff_t increment) {
  using board::heap_break;
  const std::size_t used = static_cast<std::size_t>(heap_break - __heap_start);
  if (increment > 0 && static_cast<std::size_t>(increment) > board::heap_cap - used) {
    errno = ENOMEM;
    return reinterpret_cast<void*>(-1);
  }
  if (increment < 0 && static_cast<std::size_t>(-increment) > used) {
    errno = EINVAL;
    return reinterpret_cast<void*>(-1);
  }
  char* previous = heap_break;
  heap_break += increment;
  return previous;
}
