/* Semihosting (Arm's debug-host interface, which QEMU implements with -semihosting): the
 * firmware's only output and its exit status. */
#ifndef FIRMWARE_SEMIHOST_H
#define FIRMWARE_SEMIHOST_H

#include <stddef.h>

void sh_puts(const char* s);              /* SYS_WRITE0: a NUL-terminated string to the console */
void sh_put_uint(unsigned long long v);   /* decimal */
void sh_put_hex(unsigned long v);         /* 0x..., for addresses and fault registers */
/* SYS_GET_CMDLINE: the command line QEMU was given (-semihosting-config arg=...), or "" */
const char* sh_cmdline(void);
void sh_exit(int status) __attribute__((noreturn)); /* SYS_EXIT_EXTENDED: QEMU exits with `status` */

#endif
