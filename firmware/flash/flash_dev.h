/*
 * flash_dev.h — the few flash operations the slot logic needs, behind a struct of callbacks.
 *
 * The same slot logic (flash_slots.h) runs on a plain file standing for a flash image, on a
 * Linux MTD character device (flash_posix_dev.h) and on an MCU's flash driver: each fills one
 * flash_dev_t. Nothing here knows about files or Linux.
 *
 * Geometry rules the slot logic relies on:
 *   - offsets and lengths are bytes from the start of the device (or partition);
 *   - erase() is only called with an offset and length that are multiples of erase_bytes, and
 *     leaves every byte of that range 0xFF (NOR semantics);
 *   - write() is only called on erased bytes, with offset and length multiples of write_bytes;
 *   - read() returns what the medium holds now (no cache the writer could be fooled by).
 */
#ifndef FLASH_DEV_H
#define FLASH_DEV_H

#include <stdbool.h>
#include <stdint.h>

/** The value of an erased byte. */
#define FLASH_ERASED_BYTE 0xFFu

typedef struct {
    void *ctx;              /**< the backend's own state, passed to every callback */
    uint32_t size_bytes;    /**< device (partition) size */
    uint32_t erase_bytes;   /**< erase block size, a multiple of write_bytes */
    uint32_t write_bytes;   /**< program granularity (1 for NOR): a power of two ≤ 32 */
    /** Copy `len` bytes at `offset` into `buf`. false on an I/O error. */
    bool (*read)(void *ctx, uint32_t offset, void *buf, uint32_t len);
    /** Erase the whole blocks in [offset, offset + len). false on an I/O error. */
    bool (*erase)(void *ctx, uint32_t offset, uint32_t len);
    /** Program `len` bytes from `buf` at `offset` (already erased). false on an I/O error. */
    bool (*write)(void *ctx, uint32_t offset, const void *buf, uint32_t len);
} flash_dev_t;

#endif /* FLASH_DEV_H */
