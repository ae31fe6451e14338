/* SPDX-License-Identifier: BSD-3-Clause */
/* Memory of the MPS2 AN500 board (Cortex-M7) as QEMU models it (qemu-system-arm -M
   mps2-an500): 4 MB SSRAM1 at 0 for code and read-only data, 4 MB SSRAM2/3 at
   0x20000000 for data, bss and the stack, 16 MB PSRAM at 0x60000000 for the planner's
   pool (section .pool, not zeroed: the planner does not need it). */
MEMORY
{
  CODE  (rx)  : ORIGIN = 0x00000000, LENGTH = 4M
  RAM   (rwx) : ORIGIN = 0x20000000, LENGTH = 4M
  PSRAM (rw)  : ORIGIN = 0x60000000, LENGTH = 16M
}
ENTRY(fw_reset)
SECTIONS
{
  .text : {
    KEEP(*(.vectors))
    *(.text*)
    *(.rodata*)
    . = ALIGN(8);
  } > CODE
  .ARM.exidx : { *(.ARM.exidx*) } > CODE
  __data_load = LOADADDR(.data);
  .data : { __data_start = .; *(.data*) . = ALIGN(8); __data_end = .; } > RAM AT > CODE
  .bss (NOLOAD) : { __bss_start = .; *(.bss*) *(COMMON) . = ALIGN(8); __bss_end = .; } > RAM
  .pool (NOLOAD) : { *(.pool*) } > PSRAM
  __stack_top = ORIGIN(RAM) + LENGTH(RAM);
  __stack_limit = __bss_end;
}
