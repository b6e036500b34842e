/* QEMU virt (Cortex-A53): everything in the RAM at 0x40000000 (-m 512M), where -kernel loads the
 * ELF; the paper CMU blob (18 MB) is part of the image. */
ENTRY(_start)
MEMORY { RAM (rwx) : ORIGIN = 0x40000000, LENGTH = 512M }
STACK_BYTES = 256K;
SECTIONS {
  .text : { KEEP(*(.text.boot)) *(.text .text.*) } > RAM
  .rodata : ALIGN(16) { *(.rodata .rodata.*) } > RAM
  .data : ALIGN(16) { *(.data .data.*) } > RAM
  .bss (NOLOAD) : ALIGN(16) {
    __bss_start = .;
    *(.bss .bss.* COMMON)
    . = ALIGN(16);
    __bss_end = .;
  } > RAM
  .stack (NOLOAD) : ALIGN(16) {
    __stack_bottom = .;
    . += STACK_BYTES;
    __stack_top = .;
  } > RAM
}
