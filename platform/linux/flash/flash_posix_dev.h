/*
 * flash_posix_dev.h — a flash_dev_t over a Linux path: an MTD character device or an image file.
 *
 *   - A character device is taken as MTD (/dev/mtdN): geometry from MEMGETINFO, erase with
 *     MEMERASE, program with pwrite, read with pread (mtdchar reads the medium, no cache).
 *   - A regular file stands for a flash image: size = file size, write granularity 1, and one
 *     erase block per slot (erase_bytes = size / 2), so a slot is exactly half the image; erase
 *     writes 0xFF. An image dumped from an MTD partition whose size is a multiple of twice its
 *     erase size (e.g. `mtd_debug read`) has its slots at the same offsets.
 *
 * Linux only (the MCU provides its own flash_dev_t). Every system call is checked; the first
 * failure's errno and operation are kept for the caller's message.
 */
#ifndef FLASH_POSIX_DEV_H
#define FLASH_POSIX_DEV_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#include "flash_dev.h"

typedef struct {
    flash_dev_t dev;       /**< ready to pass to flash_slots_*; dev.ctx points to this struct */
    int fd;
    bool is_mtd;
    uint8_t mtd_type;      /**< MTD_RAM, MTD_NORFLASH, ... (is_mtd only) */
    int last_errno;        /**< errno of the first failed call, 0 if none */
    const char *last_call; /**< name of that call ("pread", "MEMERASE", ...), NULL if none */
} flash_posix_t;

/**
 * Open `path` for reading (and writing when `writable`). When `create_bytes` > 0 and `path`
 * does not exist, create it as an erased image (all 0xFF) of that many bytes (even, ≥ 2 KiB).
 * On failure returns false with a message in err[0..err_len) and nothing left open.
 * The caller owns `out` (it must not move while open: dev.ctx points into it).
 */
bool flash_posix_open(flash_posix_t *out, const char *path, bool writable, uint32_t create_bytes,
                      char *err, size_t err_len);

/** Close the device (safe on a struct that failed to open). Returns false if close() failed. */
bool flash_posix_close(flash_posix_t *dev);

/** A short English description of the last failed call ("MEMERASE: Input/output error"). */
void flash_posix_describe_error(const flash_posix_t *dev, char *buf, size_t len);

#endif /* FLASH_POSIX_DEV_H */
