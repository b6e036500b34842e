/* Memory map of QEMU's mps3-an547 (Cortex-M55): the vector table and code in the 512 KiB ITCM at 0,
 * constants and blobs in the 2 MiB SRAM at 0x01000000 (the flash of this example), RAM in the
 * 4 MiB of ISRAM at 0x21000000. */
MEMORY {
  FLASH (rx) : ORIGIN = 0x00000000, LENGTH = 512K
  ROM (r)    : ORIGIN = 0x01000000, LENGTH = 2M
  RAM (rwx)  : ORIGIN = 0x21000000, LENGTH = 4M
}
REGION_ALIAS("CONST", ROM);
INCLUDE cortex_m_sections.ld
