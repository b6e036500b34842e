/* Memory map of QEMU's MPS2 boards mps2-an386 (Cortex-M4) and mps2-an500 (Cortex-M7): 4 MiB of
 * SSRAM at 0 stands for flash (vectors, code, constants, blobs), 4 MiB at 0x20000000 for RAM. */
MEMORY {
  FLASH (rx) : ORIGIN = 0x00000000, LENGTH = 4M
  RAM (rwx)  : ORIGIN = 0x20000000, LENGTH = 4M
}
REGION_ALIAS("CONST", FLASH);
INCLUDE cortex_m_sections.ld
