// Startup for the MPS2+ AN386 (Cortex-M4F) under QEMU, replacing newlib's crt0.
//
// newlib's rdimon crt0 asks the semihosting host for heap and stack bounds, and QEMU's answer does
// not match this board's memory map, so the firmware links with `--specs=rdimon.specs
// -nostartfiles` and brings the C/C++ runtime up itself:
//   1. enable the FPU (CPACR), before any floating-point instruction, or the core locks up;
//   2. copy .data from flash, clear .bss;
//   3. open the semihosting stdio handles;
//   4. run the static constructors;
//   5. exit(main()) through semihosting, so QEMU's exit code is main's status.
#include <cstddef>
#include <cstdint>
#include <cstring>

#include "board.h"

extern "C" {
extern std::uint32_t __data_load[], __data_start[], __data_end[];
extern std::uint32_t __bss_start__[], __bss_end__[];
extern std::uint32_t __stack_top[];

void initialise_monitor_handles();
void __libc_init_array();
int main();

// -nostartfiles drops crti/crtn, which would supply these; __libc_init_array calls _init.
void _init() {}
void _fini() {}
// The handle static destructors register with (exit() does not return here anyway).
void* __dso_handle = nullptr;
// libstdc++'s std::random_device refers to it; the library never uses random_device.
int getentropy(void*, std::size_t) { return -1; }

[[noreturn]] void fido_reset_body();
[[noreturn]] void Reset_Handler();
[[noreturn]] void Default_Handler();
[[noreturn]] void HardFault_Handler();
}

// Step 1 in assembly: the C++ body below may use FP registers anywhere in its prologue.
__attribute__((naked, noreturn)) void Reset_Handler() {
  __asm volatile(
      "ldr r0, =0xE000ED88   \n"  // CPACR
      "ldr r1, [r0]          \n"
      "orr r1, r1, #(0xF << 20) \n"  // CP10 and CP11: full access
      "str r1, [r0]          \n"
      "dsb                   \n"
      "isb                   \n"
      "b fido_reset_body     \n");
}

void fido_reset_body() {
  const std::size_t data_words = static_cast<std::size_t>(__data_end - __data_start);
  for (std::size_t i = 0; i < data_words; ++i) __data_start[i] = __data_load[i];
  for (std::uint32_t* p = __bss_start__; p < __bss_end__; ++p) *p = 0;
  initialise_monitor_handles();
  __libc_init_array();
  board::exit_with(main());
}

namespace {

// Semihosting SYS_WRITE0: a message that needs no stdio (a fault may have broken it).
void write0(const char* text) {
  register std::uintptr_t r0 __asm("r0") = 0x04;
  register const char* r1 __asm("r1") = text;
  __asm volatile("bkpt 0xAB" : "+r"(r0) : "r"(r1) : "memory");
}

// "<label>0x<8 hex digits>\n" through write0.
void write_hex(const char* label, std::uint32_t value) {
  char text[48];
  std::size_t n = 0;
  while (*label != '\0' && n < 32) text[n++] = *label++;
  text[n++] = '0';
  text[n++] = 'x';
  for (int shift = 28; shift >= 0; shift -= 4) text[n++] = "0123456789abcdef"[(value >> shift) & 0xFu];
  text[n++] = '\n';
  text[n] = '\0';
  write0(text);
}

std::uint32_t read_register(std::uintptr_t address) {
  return *reinterpret_cast<volatile std::uint32_t*>(address);
}

}  // namespace

void Default_Handler() {
  write0("fido board: unexpected exception\n");
  board::exit_with(3);
}

void HardFault_Handler() {
  write0("fido board: hard fault\n");
  // Configurable and hard fault status, and the faulting addresses (ARMv7-M ARM B3.2.15-19).
  write_hex("  CFSR ", read_register(0xE000ED28));
  write_hex("  HFSR ", read_register(0xE000ED2C));
  write_hex("  MMFAR ", read_register(0xE000ED34));
  write_hex("  BFAR ", read_register(0xE000ED38));
  board::exit_with(4);
}

using Handler = void (*)();
// The core loads SP from word 0 and the reset vector from word 1 (ARMv7-M ARM B1.5.3).
__attribute__((section(".isr_vector"), used)) const Handler kVectorTable[16 + 32] = {
    reinterpret_cast<Handler>(__stack_top),
    Reset_Handler,
    Default_Handler,    // NMI
    HardFault_Handler,  // HardFault
    HardFault_Handler,  // MemManage
    HardFault_Handler,  // BusFault
    HardFault_Handler,  // UsageFault
    nullptr, nullptr, nullptr, nullptr,
    Default_Handler,  // SVCall
    Default_Handler,  // DebugMonitor
    nullptr,
    Default_Handler,  // PendSV
    Default_Handler,  // SysTick
    // 32 external interrupts, none enabled by this firmware.
    Default_Handler, Default_Handler, Default_Handler, Default_Handler, Default_Handler,
    Default_Handler, Default_Handler, Default_Handler, Default_Handler, Default_Handler,
    Default_Handler, Default_Handler, Default_Handler, Default_Handler, Default_Handler,
    Default_Handler, Default_Handler, Default_Handler, Default_Handler, Default_Handler,
    Default_Handler, Default_Handler, Default_Handler, Default_Handler, Default_Handler,
    Default_Handler, Default_Handler, Default_Handler, Default_Handler, Default_Handler,
    Default_Handler, Default_Handler,
};
