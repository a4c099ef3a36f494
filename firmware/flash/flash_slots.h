/*
 * flash_slots.h — two table slots (A/B) on one flash device, power-loss safe.
 *
 * Layout (README.md in this folder has the picture):
 *   slot_bytes = floor(size_bytes / (2 · erase_bytes)) · erase_bytes; slot A at offset 0, slot B
 *   at offset slot_bytes. A slot is header (32 bytes) then payload (the table bytes), then
 *   erased padding. Header, little-endian:
 *     offset size field
 *     0      4    magic "LTSL"
 *     4      2    format version = 1
 *     6      2    header_bytes = 32 (the payload starts here)
 *     8      4    sequence: the slot with the newer sequence (serial-number order, so it wraps)
 *                 of the valid ones is active
 *     12     4    payload_bytes (1 .. slot_bytes − 32)
 *     16     4    payload CRC-32 (lat_crc32, as zlib.crc32)
 *     20     4    slot_bytes the writer used (a slot read with another geometry is invalid)
 *     24     4    reserved, 0
 *     28     4    header CRC-32 over bytes 0..27
 *
 * A write goes to the slot that is not active: erase the blocks it needs (this erases the old
 * header first of all), program the payload, read it back and compare, and only then program
 * the header — the commit. Until the header is complete the old slot stays the newest valid one,
 * so a write interrupted at any byte (or during the erase) leaves the previous table active.
 * The active slot is never erased or written.
 *
 * All functions are re-entrant for distinct devices; they use at most ~300 bytes of stack and
 * no heap. Cost is dominated by the device: a scan reads both headers and both payloads.
 */
#ifndef FLASH_SLOTS_H
#define FLASH_SLOTS_H

#include <stddef.h>
#include <stdint.h>

#include "flash_dev.h"

#define FLASH_SLOT_MAGIC "LTSL"
#define FLASH_SLOT_VERSION 1u
#define FLASH_SLOT_HEADER_BYTES 32u
#define FLASH_SLOT_COUNT 2u

typedef enum {
    FLASH_OK = 0,
    FLASH_ERR_GEOMETRY,      /**< too small for two slots, or a granularity it cannot use */
    FLASH_ERR_TOO_LARGE,     /**< payload does not fit in a slot (or is empty) */
    FLASH_ERR_READ,          /**< the device's read() failed */
    FLASH_ERR_ERASE,         /**< the device's erase() failed */
    FLASH_ERR_WRITE,         /**< the device's write() failed */
    FLASH_ERR_VERIFY,        /**< read-back differs from what was written */
    FLASH_ERR_NO_VALID_SLOT, /**< neither slot holds a valid payload */
    FLASH_ERR_BUFFER,        /**< the caller's buffer is smaller than the payload */
} flash_status_t;

typedef enum {
    FLASH_SLOT_ERASED = 0,    /**< header bytes all 0xFF: never written or erased */
    FLASH_SLOT_VALID,         /**< header and payload CRCs check */
    FLASH_SLOT_BAD_HEADER,    /**< magic, version, header CRC or layout wrong */
    FLASH_SLOT_BAD_PAYLOAD,   /**< header fine, payload CRC wrong (torn write or corruption) */
} flash_slot_state_t;

typedef struct {
    flash_slot_state_t state;
    uint32_t offset_bytes;   /**< slot start on the device */
    uint32_t sequence;       /**< from the header (valid and bad-payload slots) */
    uint32_t payload_bytes;  /**< from the header (valid and bad-payload slots) */
    uint32_t payload_crc;    /**< from the header (valid and bad-payload slots) */
} flash_slot_info_t;

/** What a scan found. active is FLASH_SLOT_COUNT when no slot is valid. */
typedef struct {
    uint32_t slot_bytes;
    flash_slot_info_t slot[FLASH_SLOT_COUNT];
    uint32_t active;
} flash_slots_t;

/** Slot size for a device (0 when it cannot hold two slots). O(1). */
uint32_t flash_slots_slot_bytes(const flash_dev_t *dev);

/** Largest payload a slot takes on this device (0 when it cannot hold two slots). O(1). */
uint32_t flash_slots_capacity(const flash_dev_t *dev);

/**
 * Read both slots' headers and check their payload CRCs; fill `out` (always, even on error).
 * Returns FLASH_OK when at least one slot is valid, FLASH_ERR_NO_VALID_SLOT when none is,
 * FLASH_ERR_GEOMETRY or FLASH_ERR_READ. Cost: reads header + payload of both slots.
 */
flash_status_t flash_slots_scan(const flash_dev_t *dev, flash_slots_t *out);

/**
 * Copy the payload of slot `index` (as reported by a scan) into buf[0..cap) and re-check its
 * CRC on the bytes copied (the medium may have changed since the scan). Returns FLASH_OK,
 * FLASH_ERR_BUFFER (cap < payload), FLASH_ERR_READ or FLASH_ERR_VERIFY (CRC now wrong).
 */
flash_status_t flash_slots_read_payload(const flash_dev_t *dev, const flash_slots_t *scan,
                                        uint32_t index, void *buf, size_t cap);

/**
 * Write `len` bytes as the new active payload (see the file comment for the steps). On
 * FLASH_OK the payload is active with sequence = old active + 1 (1 on an empty device), and
 * `*after` (may be NULL) holds the scan that confirmed it (after->active is the written slot).
 * On any error the previously active slot is still active. Refuses before touching the device
 * with FLASH_ERR_TOO_LARGE or FLASH_ERR_GEOMETRY. Cost: erase of ceil((32 + len) / erase_bytes)
 * blocks, len + 32 bytes programmed, then two scans' worth of reads.
 */
flash_status_t flash_slots_write(const flash_dev_t *dev, const void *payload, uint32_t len,
                                 flash_slots_t *after);

/** Short constant English names, for logs and the CLI. */
const char *flash_status_name(flash_status_t status);
const char *flash_slot_state_name(flash_slot_state_t state);

#endif /* FLASH_SLOTS_H */
