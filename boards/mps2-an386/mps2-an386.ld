/* Arm MPS2+ AN386 (Cortex-M4F) as QEMU models it (`qemu-system-arm -M mps2-an386`):
   4 MiB of code memory (ZBT SSRAM1) at 0x00000000, 4 MiB of data memory (ZBT SSRAM2/3) at
   0x20000000. The vector table sits at 0x0, where the core fetches its first SP and PC.
   RAM holds, from the bottom: .data, .bss, the heap (grown by _sbrk up to __heap_limit), and
   the main stack at the top (FIDO_STACK_BYTES, growing down). */
MEMORY
{
  FLASH (rx)  : ORIGIN = 0x00000000, LENGTH = 4M
  RAM   (rwx) : ORIGIN = 0x20000000, LENGTH = 4M
}

ENTRY(Reset_Handler)

__stack_bytes = 64K;

SECTIONS
{
  .isr_vector : { KEEP(*(.isr_vector)) } > FLASH

  .text :
  {
    *(.text .text.*)
    KEEP(*(.init)) KEEP(*(.fini))
    *(.rodata .rodata.*)
    . = ALIGN(4);
  } > FLASH

  /* C++ exception unwinding tables */
  .ARM.extab : { *(.ARM.extab* .gnu.linkonce.armextab.*) } > FLASH
  .ARM.exidx : { __exidx_start = .; *(.ARM.exidx* .gnu.linkonce.armexidx.*) __exidx_end = .; } > FLASH

  .preinit_array : { PROVIDE_HIDDEN(__preinit_array_start = .); KEEP(*(.preinit_array)) PROVIDE_HIDDEN(__preinit_array_end = .); } > FLASH
  .init_array : { PROVIDE_HIDDEN(__init_array_start = .); KEEP(*(SORT(.init_array.*))) KEEP(*(.init_array)) PROVIDE_HIDDEN(__init_array_end = .); } > FLASH
  .fini_array : { PROVIDE_HIDDEN(__fini_array_start = .); KEEP(*(SORT(.fini_array.*))) KEEP(*(.fini_array)) PROVIDE_HIDDEN(__fini_array_end = .); } > FLASH

  __data_load = LOADADDR(.data);
  .data : ALIGN(8)
  {
    __data_start = .;
    *(.data .data.*)
    *(.got .got.*)  /* empty unless something was built position-independent */
    . = ALIGN(8);
    __data_end = .;
  } > RAM AT > FLASH

  .bss (NOLOAD) : ALIGN(8)
  {
    __bss_start__ = .;
    *(.bss .bss.*) *(COMMON)
    . = ALIGN(8);
    __bss_end__ = .;
  } > RAM

  /* newlib and libgloss look for `end` (and `__end__`) as the start of the heap. */
  . = ALIGN(8);
  end = .;
  __end__ = .;
  __heap_start = .;
  __stack_top = ORIGIN(RAM) + LENGTH(RAM);
  __heap_limit = __stack_top - __stack_bytes;

  ASSERT(__heap_start < __heap_limit, "no room left for the heap")
}
