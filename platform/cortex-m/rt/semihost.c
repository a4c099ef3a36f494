/* semihost.c — SYS_WRITE0 and SYS_EXIT over BKPT 0xAB (see semihost.h). */
#include "semihost.h"

enum {
    SYS_WRITE0 = 0x04,
    SYS_EXIT = 0x18,
    ADP_STOPPED_APPLICATION_EXIT = 0x20026, /* qemu: exit status 0 */
    ADP_STOPPED_RUNTIME_ERROR = 0x20023,    /* qemu: exit status 1 */
};

static void semihost_call(uint32_t op, const void *arg)
{
    register uint32_t r0 __asm__("r0") = op;
    register const void *r1 __asm__("r1") = arg;
    __asm__ volatile("bkpt 0xAB" : "+r"(r0) : "r"(r1) : "memory");
}

void semihost_write0(const char *text)
{
    semihost_call(SYS_WRITE0, text);
}

void semihost_write_int(int64_t value)
{
    char buf[24];
    char *p = buf + sizeof buf;
    *--p = '\0';
    /* magnitude as unsigned, so INT64_MIN works too */
    uint64_t mag = value < 0 ? 0u - (uint64_t)value : (uint64_t)value;
    do {
        *--p = (char)('0' + (char)(mag % 10u));
        mag /= 10u;
    } while (mag != 0u);
    if (value < 0) {
        *--p = '-';
    }
    semihost_write0(p);
}

_Noreturn void semihost_exit(bool passed)
{
    /* on AArch32 the reason code itself is the argument */
    semihost_call(SYS_EXIT, (const void *)(uintptr_t)(passed ? ADP_STOPPED_APPLICATION_EXIT
                                                             : ADP_STOPPED_RUNTIME_ERROR));
    for (;;) {
    }
}
