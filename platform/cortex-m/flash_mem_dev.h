/*
 * flash_mem_dev.h — a flash_dev_t (firmware/flash/flash_dev.h) over memory-mapped flash: the
 * image's flash region, read in place by the same A/B slot code latctld runs over an MTD
 * device. Read-only here: erase and write report an error (programming is the host's
 * latctl-flash, or an MCU flash controller driver behind the same callbacks).
 * Geometry: the region's size, erase block = half of it (as latctl-flash lays out an image
 * file: one block per slot), write granularity 1.
 */
#ifndef FLASH_MEM_DEV_H
#define FLASH_MEM_DEV_H

#include <stdint.h>

#include "flash_dev.h"

/** A device over [base, base + size_bytes). `base` must outlive the device. */
flash_dev_t flash_mem_dev(const uint8_t *base, uint32_t size_bytes);

#endif /* FLASH_MEM_DEV_H */
