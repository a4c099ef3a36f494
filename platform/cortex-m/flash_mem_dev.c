/* flash_mem_dev.c — memory-mapped, read-only flash device (see flash_mem_dev.h). */
#include "flash_mem_dev.h"

#include <stdbool.h>
#include <string.h>

typedef struct {
    const uint8_t *base;
    uint32_t size;
} mem_region_t;

/* one region per image: the device's ctx points here */
static mem_region_t region;

static bool mem_read(void *ctx, uint32_t offset, void *buf, uint32_t len)
{
    const mem_region_t *r = ctx;
    if (offset > r->size || len > r->size - offset) {
        return false;
    }
    memcpy(buf, r->base + offset, len);
    return true;
}

static bool mem_erase(void *ctx, uint32_t offset, uint32_t len)
{
    (void)ctx;
    (void)offset;
    (void)len;
    return false;
}

static bool mem_write(void *ctx, uint32_t offset, const void *buf, uint32_t len)
{
    (void)ctx;
    (void)offset;
    (void)buf;
    (void)len;
    return false;
}

flash_dev_t flash_mem_dev(const uint8_t *base, uint32_t size_bytes)
{
    region = (mem_region_t){base, size_bytes};
    const flash_dev_t dev = {
        .ctx = &region, .size_bytes = size_bytes, .erase_bytes = size_bytes / 2u,
        .write_bytes = 1u, .read = mem_read, .erase = mem_erase, .write = mem_write,
    };
    return dev;
}
