/* semihost_file.c — semihosting file I/O (see semihost_file.h). */
#include "semihost_file.h"

#include <string.h>

enum {
    SYS_OPEN = 0x01,
    SYS_CLOSE = 0x02,
    SYS_WRITE = 0x05,
    SYS_READ = 0x06,
    MODE_RB = 1, /* fopen mode "rb" */
    MODE_WB = 5, /* "wb" */
};

static int32_t call(uint32_t op, const void *args)
{
    register uint32_t r0 __asm__("r0") = op;
    register const void *r1 __asm__("r1") = args;
    __asm__ volatile("bkpt 0xAB" : "+r"(r0) : "r"(r1) : "memory");
    return (int32_t)r0;
}

bool semihost_file_open(semihost_file_t *f, const char *path, bool write)
{
    const uint32_t args[3] = {(uint32_t)(uintptr_t)path, write ? MODE_WB : MODE_RB,
                              (uint32_t)strlen(path)};
    f->handle = call(SYS_OPEN, args);
    return f->handle >= 0;
}

void semihost_file_close(semihost_file_t *f)
{
    if (f->handle >= 0) {
        const uint32_t args[1] = {(uint32_t)f->handle};
        (void)call(SYS_CLOSE, args);
        f->handle = -1;
    }
}

/* SYS_READ / SYS_WRITE return the number of bytes NOT transferred */
static bool port_read(void *ctx, void *buf, uint32_t len)
{
    const semihost_file_t *f = ctx;
    const uint32_t args[3] = {(uint32_t)f->handle, (uint32_t)(uintptr_t)buf, len};
    return call(SYS_READ, args) == 0;
}

static bool port_write(void *ctx, const void *buf, uint32_t len)
{
    const semihost_file_t *f = ctx;
    const uint32_t args[3] = {(uint32_t)f->handle, (uint32_t)(uintptr_t)buf, len};
    return call(SYS_WRITE, args) == 0;
}

frame_port_t semihost_file_port(semihost_file_t *f)
{
    const frame_port_t p = {f, port_read, port_write};
    return p;
}
