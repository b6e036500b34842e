/* Start-up for the Cortex-A53 on QEMU's virt board (entered at EL1 from -kernel, no firmware, no
 * Linux): stack, exception vectors, FP/SIMD access, alignment checking on with the MMU left off
 * (every data access is then to Device memory, as on real hardware before the MMU is set up, and
 * any unaligned one faults), .bss zeroed (the ELF loader places .data in RAM), then main. */
    .section .text.boot, "ax"
    .global _start
_start:
    ldr     x0, =__stack_top
    mov     sp, x0
    adr     x0, vectors
    msr     vbar_el1, x0
    mov     x0, #(3 << 20)          /* CPACR_EL1.FPEN: FP/SIMD not trapped */
    msr     cpacr_el1, x0
    isb
    mrs     x0, sctlr_el1
    orr     x0, x0, #(1 << 1)       /* A: alignment fault checking */
    bic     x0, x0, #1              /* M: MMU off */
    msr     sctlr_el1, x0
    isb
    ldr     x0, =__bss_start
    ldr     x1, =__bss_end
1:  cmp     x0, x1
    b.hs    2f
    str     xzr, [x0], #8
    b       1b
2:  bl      main
    bl      sh_exit

/* Every exception is a fault here (no interrupt is enabled): report the syndrome, the address
 * of the instruction and the faulting address, then exit with status 3 (a53_fault). */
    .macro  vector
    .balign 0x80
    mrs     x0, esr_el1
    mrs     x1, elr_el1
    mrs     x2, far_el1
    b       a53_fault
    .endm
    .balign 0x800
vectors:
    .rept   16
    vector
    .endr
