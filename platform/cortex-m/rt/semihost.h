/*
 * semihost.h — the two ARM semihosting calls the bare-metal test images need: print a string
 * on the host's stdout, and end the run with a pass/fail exit status (qemu-system-arm with
 * -semihosting-config enable=on,target=native). BKPT 0xAB with the operation in r0 and its
 * argument in r1 (ARM "Semihosting for AArch32 and AArch64", v2.0). Without a debugger or
 * qemu attached the BKPT faults, so these are for test images only.
 */
#ifndef SEMIHOST_H
#define SEMIHOST_H

#include <stdbool.h>
#include <stdint.h>

/** Write the NUL-terminated `text` to the host console (SYS_WRITE0). */
void semihost_write0(const char *text);

/** Write a signed decimal integer (no libc formatting needed). */
void semihost_write_int(int64_t value);

/** End the run: host exit status 0 when `passed`, else 1 (SYS_EXIT). Does not return. */
_Noreturn void semihost_exit(bool passed);

#endif /* SEMIHOST_H */
