/* SPDX-License-Identifier: Apache-2.0 */
/* Linker script for QEMU's MPS2 boards (AN385 Cortex-M3, AN386 Cortex-M4, AN500 Cortex-M7): code and
   read-only data in ZBT SSRAM1 at 0x00000000 (booted from there: the vector table is at 0), data, bss,
   and the stack in SSRAM2/3 at 0x20000000. No heap: nothing provides one, and the image test checks
   that no allocator is linked. */
MEMORY
{
  FLASH (rx)  : ORIGIN = 0x00000000, LENGTH = 4M
  RAM   (rwx) : ORIGIN = 0x20000000, LENGTH = 4M
}

STACK_SIZE = 0x4000; /* 16 KiB: the control step needs under 2 KiB (docs/performance.md) */

ENTRY(ntoa_reset_handler)

SECTIONS
{
  .text :
  {
    KEEP(*(.vectors))
    *(.text .text.*)
    *(.rodata .rodata.*)
    . = ALIGN(4);
    __init_array_start = .;
    KEEP(*(SORT(.init_array.*)))
    KEEP(*(.init_array))
    __init_array_end = .;
  } > FLASH
  .ARM.exidx : { *(.ARM.exidx* .gnu.linkonce.armexidx.*) } > FLASH

  __data_load = LOADADDR(.data);
  .data : ALIGN(4)
  {
    __data_start = .;
    *(.data .data.*)
    . = ALIGN(4);
    __data_end = .;
  } > RAM AT > FLASH

  .bss (NOLOAD) : ALIGN(4)
  {
    __bss_start = .;
    *(.bss .bss.* COMMON)
    . = ALIGN(4);
    __bss_end = .;
  } > RAM

  .stack (NOLOAD) : ALIGN(8)
  {
    . = . + STACK_SIZE;
    __stack_top = .;
  } > RAM
}
