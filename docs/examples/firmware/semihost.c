/* Semihosting calls (semihost.h): an operation number and a pointer to its parameter block, then
 * the trap the debug host watches for: BKPT 0xAB on M-profile, HLT 0xF000 on AArch64. */
#include "semihost.h"

enum { SYS_WRITE0 = 0x04, SYS_GET_CMDLINE = 0x15, SYS_EXIT_EXTENDED = 0x20 };
enum { ADP_STOPPED_APPLICATION_EXIT = 0x20026 };

static long semihost(long op, const void* arg) {
#if defined(__aarch64__)
  register long x0 __asm__("x0") = op;
  register const void* x1 __asm__("x1") = arg;
  __asm__ volatile("hlt #0xf000" : "+r"(x0) : "r"(x1) : "memory");
  return x0;
#else
  register long r0 __asm__("r0") = op;
  register const void* r1 __asm__("r1") = arg;
  __asm__ volatile("bkpt #0xab" : "+r"(r0) : "r"(r1) : "memory");
  return r0;
#endif
}

void sh_puts(const char* s) { semihost(SYS_WRITE0, s); }

void sh_put_uint(unsigned long long v) {
  char buf[24];
  int i = (int)sizeof buf - 1;
  buf[i] = '\0';
  do {
    buf[--i] = (char)('0' + v % 10);
    v /= 10;
  } while (v != 0);
  sh_puts(buf + i);
}

void sh_put_hex(unsigned long v) {
  char buf[2 + 2 * sizeof v + 1];
  int i;
  buf[0] = '0', buf[1] = 'x';
  for (i = 0; i < (int)(2 * sizeof v); ++i) buf[2 + i] = "0123456789abcdef"[(v >> (4 * (2 * sizeof v - 1 - i))) & 15];
  buf[sizeof buf - 1] = '\0';
  sh_puts(buf);
}

const char* sh_cmdline(void) {
  static char line[128];
  struct {
    char* buf;
    long len;
  } block = {line, (long)sizeof line};
  if (semihost(SYS_GET_CMDLINE, &block) != 0) line[0] = '\0';
  return line;
}

void sh_exit(int status) {
  /* Both words are the target's register width (64-bit on AArch64). */
  const long block[2] = {ADP_STOPPED_APPLICATION_EXIT, status};
  semihost(SYS_EXIT_EXTENDED, block);
  for (;;) {
  }
}
