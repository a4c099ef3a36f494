/* nor_sim.c — RAM NOR flash with a power-loss budget (see nor_sim.h). */
#include "nor_sim.h"

#include <string.h>

static bool spend(nor_sim_t *s)
{
    if (s->budget == 0) {
        s->dead = true;
        return false;
    }
    if (s->budget > 0) {
        s->budget--;
    }
    return true;
}

static bool in_range(const nor_sim_t *s, uint32_t offset, uint32_t len)
{
    return offset <= s->dev.size_bytes && len <= s->dev.size_bytes - offset;
}

static bool sim_read(void *ctx, uint32_t offset, void *buf, uint32_t len)
{
    nor_sim_t *const s = ctx;
    if (s->dead || s->fail_reads || s->reads_left == 0 || !in_range(s, offset, len)) {
        return false;
    }
    if (s->reads_left > 0) {
        s->reads_left--;
    }
    memcpy(buf, s->mem + offset, len);
    return true;
}

static bool sim_erase(void *ctx, uint32_t offset, uint32_t len)
{
    nor_sim_t *const s = ctx;
    if (s->dead || !in_range(s, offset, len) || offset % s->dev.erase_bytes != 0u ||
        len % s->dev.erase_bytes != 0u) {
        return false;
    }
    for (uint32_t i = 0; i < len; i++) {
        if (!spend(s)) {
            return false;
        }
        s->mem[offset + i] = FLASH_ERASED_BYTE;
    }
    return true;
}

static bool sim_write(void *ctx, uint32_t offset, const void *buf, uint32_t len)
{
    nor_sim_t *const s = ctx;
    const uint8_t *const src = buf;
    if (s->dead || !in_range(s, offset, len) || offset % s->dev.write_bytes != 0u ||
        len % s->dev.write_bytes != 0u) {
        return false;
    }
    for (uint32_t i = 0; i < len; i++) {
        if (!spend(s)) {
            /* torn: the lowest bit still to clear stays set, the others are programmed */
            const uint8_t to_clear = (uint8_t)~src[i];
            s->mem[offset + i] &= (uint8_t)(src[i] | (to_clear & (uint8_t)(0u - to_clear)));
            return false;
        }
        if ((long)(offset + i) != s->stuck_offset) {
            s->mem[offset + i] &= src[i];
        }
    }
    return true;
}

void nor_sim_init(nor_sim_t *s, uint8_t *mem, uint32_t size_bytes, uint32_t erase_bytes,
                  uint32_t write_bytes)
{
    *s = (nor_sim_t){
        .dev = {.ctx = s, .size_bytes = size_bytes, .erase_bytes = erase_bytes,
                .write_bytes = write_bytes, .read = sim_read, .erase = sim_erase,
                .write = sim_write},
        .mem = mem,
        .budget = NOR_SIM_UNLIMITED,
        .stuck_offset = -1,
        .reads_left = NOR_SIM_UNLIMITED,
    };
}
