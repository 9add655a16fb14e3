// What firmware needs from a board (boards/<name>/board.cpp implements it; boards/host/ is a stub
// for running the same firmware code on a host, e.g. under callgrind): instruction counting, heap
// accounting and exit. On the MPS2-AN386 startup (vector table, reset handler) is in startup.cpp.
#pragma once

#include <cstddef>
#include <cstdint>

namespace board {

// A free-running count of executed instructions, valid when QEMU runs with `-icount shift=0`
// (virtual time advances 1 ns per instruction). Read from the CMSDK APB TIMER0, which counts down
// at the 25 MHz peripheral clock, so the resolution is 40 instructions; the count wraps after
// 2^32 ticks (about 171 G instructions). Call start_instruction_counter() once first.
void start_instruction_counter();
std::uint64_t instructions();

// The heap (_sbrk) is capped at `bytes` from its start; malloc fails (and operator new throws
// std::bad_alloc) beyond it. The default cap is all RAM between .bss and the stack.
void set_heap_limit(std::size_t bytes);
// Bytes of heap handed out by _sbrk so far (newlib never gives any back): the high-water mark.
std::size_t heap_high_water();
// Heap bytes between the heap start and the stack, whatever the limit.
std::size_t heap_capacity();

// Ends the QEMU run with `status` as its exit code (semihosting SYS_EXIT_EXTENDED), after
// flushing stdio.
[[noreturn]] void exit_with(int status);

}  // namespace board
