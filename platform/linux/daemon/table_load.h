/*
 * table_load.h — the gain table latctld steers with: loaded once, validated, then read-only.
 *
 * table_source_load (platform/linux/flash/table_source.h) reads `--table SPEC` — a table file, a
 * flash device or image with A/B slots (newest valid slot), or "builtin" — and validates it.
 * table_load then copies the bytes into a private page-aligned mapping, makes it read-only
 * (mprotect PROT_READ: a stray write faults instead of silently changing a gain), opens the
 * view on that copy with lat_table_open, and checks with vehicle_file_matches_table that the
 * table was solved for the vehicle file's parameters and Q/R. Only then is the image handed
 * out; the cycle only reads it. A SIGHUP reload (loop.c) loads a second image the same way and
 * swaps it in only when it loaded; a failed reload leaves the image in use untouched.
 */
#ifndef DAEMON_TABLE_LOAD_H
#define DAEMON_TABLE_LOAD_H

#include <stddef.h>

#include "lat_table.h"
#include "table_source.h"
#include "vehicle_file.h"

typedef struct {
    void *map;                /**< read-only mapping holding the bytes; NULL when empty */
    size_t map_bytes;         /**< mapping length (whole pages) */
    lat_table_t table;        /**< validated view into map */
    table_source_kind_t kind; /**< where it came from */
    char origin[64];          /**< for the log: "file", "builtin", "slot B, sequence 7" */
} daemon_table_image_t;

typedef enum {
    TABLE_LOAD_OK = 0,
    TABLE_LOAD_BAD_SOURCE, /**< missing, unreadable, corrupt: table_source_load refused it */
    TABLE_LOAD_MISMATCH,   /**< valid, but solved for another vehicle or Q/R */
    TABLE_LOAD_SYSTEM,     /**< mmap/mprotect failed */
} daemon_table_load_status_t;

/**
 * Load table `spec` for vehicle file `vf` into `out` (which must be empty: zeroed or released).
 * On failure `out` stays empty and `err` holds one line naming the table and why, e.g.
 * "table: tables/x.bin: CRC mismatch". Cost: one read of the source, two CRC passes, one copy.
 */
daemon_table_load_status_t table_load(const char *spec, const vehicle_file_t *vf,
                                      daemon_table_image_t *out, char *err, size_t err_len);

/** Unmap and empty `img` (idempotent). */
void table_image_release(daemon_table_image_t *img);

#endif /* DAEMON_TABLE_LOAD_H */
