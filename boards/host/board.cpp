// A stand-in board for hosts, so that firmware code (examples/mcu_flash) runs unchanged on a PC:
// under callgrind, which counts the instructions itself, for the x86 side of
// docs/small-hardware.md. It counts nothing and caps nothing.
#include "board.h"

#include <cstdio>
#include <cstdlib>

namespace board {

void start_instruction_counter() {}
std::uint64_t instructions() { return 0; }
void set_heap_limit(std::size_t) {}
std::size_t heap_high_water() { return 0; }
std::size_t heap_capacity() { return 0; }
void exit_with(int status) {
  std::fflush(nullptr);
  std::exit(status);
}

}  // namespace board
