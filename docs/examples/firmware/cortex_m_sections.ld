/* Sections of the Cortex-M images (included by the board scripts, which define FLASH, CONST and
 * RAM). The stack is the top FW_STACK_BYTES of RAM; the firmware paints it to measure its peak. */
ENTRY(reset_handler)
STACK_BYTES = 64K;
SECTIONS {
  .text : {
    KEEP(*(.vectors))
    *(.text .text.*)
  } > FLASH
  .rodata : ALIGN(16) {
    *(.rodata .rodata.*)
  } > CONST
  .ARM.exidx : { *(.ARM.exidx*) } > CONST
  .data : ALIGN(8) {
    __data_start = .;
    *(.data .data.*)
    . = ALIGN(8);
    __data_end = .;
  } > RAM AT > CONST
  __data_load = LOADADDR(.data);
  .bss (NOLOAD) : ALIGN(16) {
    __bss_start = .;
    *(.bss .bss.* COMMON)
    . = ALIGN(8);
    __bss_end = .;
  } > RAM
  .stack (NOLOAD) : ALIGN(8) {
    __stack_bottom = .;
    . += STACK_BYTES;
    __stack_top = .;
  } > RAM
}
