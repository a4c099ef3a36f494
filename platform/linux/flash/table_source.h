/*
 * table_source.h — where a gain table comes from: "builtin", a table file, or A/B flash slots.
 *
 * One call turns the daemon's `--table SPEC` (and latctl-flash's TABLE argument) into validated
 * table bytes:
 *   - "builtin"            the table linked into the program (builtin_table.h), not copied;
 *   - a regular file whose first bytes are the table magic "LQRK": the file, read whole;
 *   - an MTD character device or any other regular file: a slot image (flash_slots.h); the
 *     newest valid slot whose payload is also a valid table is used, else the older valid one.
 * Every table is checked with lat_table_open (magic, version, size, CRC, layout) before it is
 * returned; comparing it with a vehicle file is the caller's business.
 *
 * Linux only (files). Not re-entrant with respect to the same `out`.
 */
#ifndef TABLE_SOURCE_H
#define TABLE_SOURCE_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#include "lat_table.h"

#define TABLE_SOURCE_BUILTIN "builtin"

typedef enum {
    TABLE_SOURCE_KIND_BUILTIN = 0,
    TABLE_SOURCE_KIND_FILE,
    TABLE_SOURCE_KIND_SLOT,
} table_source_kind_t;

typedef struct {
    lat_table_t table;          /**< validated view into `bytes` */
    const uint8_t *bytes;       /**< the table image, 16-byte aligned, read-only to the caller */
    size_t len;                 /**< == total_bytes of the table */
    table_source_kind_t kind;
    uint32_t slot_index;        /**< KIND_SLOT: 0 = A, 1 = B */
    uint32_t slot_sequence;     /**< KIND_SLOT: that slot's sequence number */
    bool slot_fallback;         /**< KIND_SLOT: the newest valid slot was not a valid table */
    void *owned;                /**< heap copy released by table_source_release (NULL: builtin) */
} table_source_t;

/**
 * Load and validate the table named by `spec` into `out`. On failure returns false with the
 * reason in err[0..err_len) (e.g. "/dev/mtd0: no valid slot (A: bad payload CRC, B: erased)",
 * "tables/x.bin: table CRC mismatch") and `out` holds nothing to release. On success release
 * `out` with table_source_release when done. Cost: one read of the file, or a slot scan (both
 * slots' headers and payloads) plus one payload read; one heap allocation except for builtin.
 */
bool table_source_load(const char *spec, table_source_t *out, char *err, size_t err_len);

/** Free what table_source_load allocated (safe to call twice, or after a failed load). */
void table_source_release(table_source_t *src);

/** "builtin", "file" or "slot". */
const char *table_source_kind_name(table_source_kind_t kind);

#endif /* TABLE_SOURCE_H */
