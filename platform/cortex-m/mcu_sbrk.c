/*
 * mcu_sbrk.c — the one allocator newlib asks for: its strtod (the vehicle-file parser, at
 * start-up only) takes big-integer scratch through malloc. A fixed arena, never given back to
 * the system; running out sets ENOMEM (strtod then fails and the parse reports the key).
 */
#include <errno.h>
#include <stddef.h>
#include <stdint.h>

void *_sbrk(ptrdiff_t incr);

#define MCU_HEAP_BYTES 4096u

static uint8_t arena[MCU_HEAP_BYTES] __attribute__((aligned(8)));
static size_t used;

void *_sbrk(ptrdiff_t incr)
{
    if (incr < 0 || (size_t)incr > MCU_HEAP_BYTES - used) {
        errno = ENOMEM;
        return (void *)-1;
    }
    void *p = arena + used;
    used += (size_t)incr;
    return p;
}
