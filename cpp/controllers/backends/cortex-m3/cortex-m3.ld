/* SPDX-License-Identifier: MIT */
/* Memory map of the reference Cortex-M3 part, an STM32F103RB (128 KB flash, 20 KB SRAM); for
 * another part change the two LENGTHs (and the ORIGINs if its memories sit elsewhere). The
 * stack grows down from the top of RAM; a program whose data leaves it less than
 * USSR_MIN_STACK bytes fails to link instead of failing at run time. */
MEMORY
{
  FLASH (rx)  : ORIGIN = 0x08000000, LENGTH = 128K
  RAM   (rwx) : ORIGIN = 0x20000000, LENGTH = 20K
}

ENTRY(Reset_Handler)
_estack = ORIGIN(RAM) + LENGTH(RAM);
USSR_MIN_STACK = 1K;

SECTIONS
{
  .isr_vector : { KEEP(*(.isr_vector)) } > FLASH
  .text : { *(.text*) *(.rodata*) . = ALIGN(4); } > FLASH
  .ARM.exidx : { *(.ARM.exidx*) } > FLASH
  _sidata = LOADADDR(.data);
  .data : { _sdata = .; *(.data*) . = ALIGN(4); _edata = .; } > RAM AT > FLASH
  .bss (NOLOAD) : { _sbss = .; *(.bss*) *(COMMON) . = ALIGN(4); _ebss = .; } > RAM
  end = _ebss; /* newlib's sbrk: the heap, if a program uses one, starts here */
}
ASSERT(_ebss + USSR_MIN_STACK <= _estack, "RAM overflow: .data and .bss leave less than USSR_MIN_STACK bytes for the stack")
