/*
 * flash_region.h — the image's table flash region: an A/B slot image (firmware/flash/README.md)
 * made at build time by `latctl-flash write` and linked into the image's flash
 * (flash_region.S, section .rodata.latctl_flash_region, 16-byte aligned).
 */
#ifndef FLASH_REGION_H
#define FLASH_REGION_H

#include <stdint.h>

extern const uint8_t latctl_flash_region[];
extern const uint32_t latctl_flash_region_bytes;

#endif /* FLASH_REGION_H */
