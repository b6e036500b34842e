/* Start-up for the Cortex-M boards: the vector table, a reset handler that enables the FPU (and
 * with it Helium on the M55), copies .data from flash to RAM, zeroes .bss and calls main, and one
 * fault handler that reports the fault registers over semihosting and exits with status 3.
 * The symbols come from the board's linker script (mps2.ld, mps3_an547.ld). */
#include <stdint.h>

#include "semihost.h"

extern uint32_t __data_load[], __data_start[], __data_end[], __bss_start[], __bss_end[], __stack_top[];
int main(void);

#define REG(addr) (*(volatile uint32_t*)(addr))
#define SCB_CPACR REG(0xE000ED88u) /* coprocessor access: CP10/CP11 = the FPU (and MVE) */
#define SCB_CFSR REG(0xE000ED28u)  /* configurable fault status */
#define SCB_HFSR REG(0xE000ED2Cu)  /* hard fault status */
#define SCB_MMFAR REG(0xE000ED34u)
#define SCB_BFAR REG(0xE000ED38u)

void reset_handler(void) __attribute__((noreturn));
void reset_handler(void) {
  uint32_t *src = __data_load, *dst;
  SCB_CPACR |= 0xFu << 20; /* full access to CP10 and CP11 */
  __asm__ volatile("dsb\n isb" ::: "memory");
  for (dst = __data_start; dst < __data_end;) *dst++ = *src++;
  for (dst = __bss_start; dst < __bss_end;) *dst++ = 0;
  sh_exit(main());
}

/* Entered with the exception frame on the stack that was in use: r0-r3, r12, lr, pc, xpsr. */
void fault_report(const uint32_t* frame) __attribute__((noreturn, used));
void fault_report(const uint32_t* frame) {
  sh_puts("FAULT pc=");
  sh_put_hex(frame[6]);
  sh_puts(" cfsr=");
  sh_put_hex(SCB_CFSR);
  sh_puts(" hfsr=");
  sh_put_hex(SCB_HFSR);
  sh_puts(" mmfar=");
  sh_put_hex(SCB_MMFAR);
  sh_puts(" bfar=");
  sh_put_hex(SCB_BFAR);
  sh_puts("\n");
  sh_exit(3);
}

/* Bit 2 of EXC_RETURN (lr) says which stack holds the frame. */
__attribute__((naked)) void fault_handler(void) {
  __asm__ volatile(
      "tst lr, #4\n"
      "ite eq\n"
      "mrseq r0, msp\n"
      "mrsne r0, psp\n"
      "b fault_report\n");
}

/* Initial stack pointer, then reset, NMI, the four faults, reserved words, SVCall, debug, PendSV,
 * SysTick. No peripheral interrupt is enabled, so the table ends there. */
#define V(f) ((uintptr_t)(f))
__attribute__((section(".vectors"), used)) static const uintptr_t vectors[16] = {
    V(__stack_top),   V(reset_handler), V(fault_handler), V(fault_handler), V(fault_handler), V(fault_handler),
    V(fault_handler), 0,                0,                0,                0,                V(fault_handler),
    V(fault_handler), 0,                V(fault_handler), V(fault_handler),
};
