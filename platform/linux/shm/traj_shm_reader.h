/*
 * traj_shm_reader.h — the read side of the trajectory shared memory (layout and seqlock in
 * traj_shm.h): open an object read-only, and copy consistent, validated snapshots of it into
 * caller memory. The reader never writes to the object, never blocks and never trusts what it
 * reads: every snapshot is checked (traj_shm_check.h) on the private copy.
 *
 * Resizing: a writer may grow an object (traj_shm_writer.h never shrinks one); the reader
 * notices a larger capacity and remaps. Replacing the object (unlink + create) is not seen by an
 * open reader: its publish time stops advancing, so a caller that reopens on staleness recovers.
 * One reader instance per thread; several readers (processes) per object are fine.
 */
#ifndef TRAJ_SHM_READER_H
#define TRAJ_SHM_READER_H

#include <stddef.h>
#include <stdint.h>

#include "traj_shm.h"
#include "traj_shm_check.h"

/** How many copies a snapshot tries while the writer keeps updating before it says BUSY. */
#define TRAJ_SHM_SNAPSHOT_TRIES 8u

/** Before each copy, how many seq loads the reader spends waiting for a write to finish. */
#define TRAJ_SHM_SPIN_LOADS 4096u

typedef struct {
    int fd;                          /**< -1 when closed */
    const traj_shm_header_t *header; /**< the read-only mapping, NULL when closed */
    size_t map_bytes;                /**< bytes mapped (the object's size at the last (re)map) */
    uint64_t torn_copies;            /**< copies discarded because seq moved during them */
} traj_shm_reader_t;

/** What one accepted (or content-rejected) snapshot was. */
typedef struct {
    uint64_t seq;            /**< the (even) sequence number the copy is consistent with */
    uint32_t count;          /**< points copied */
    uint32_t capacity;       /**< capacity of the object at that time */
    int64_t publish_time_ns; /**< writer's CLOCK_MONOTONIC at publish */
    int32_t origin_x_mm;     /**< map position of the points' local origin */
    int32_t origin_y_mm;
    uint32_t bad_index;      /**< NONFINITE / ZERO_SEGMENT / BAD_KAPPA: the offending point */
} traj_shm_snapshot_t;

/**
 * Open shm object `name` (e.g. TRAJ_SHM_DEFAULT_NAME) read-only and map it. Returns OK,
 * NO_OBJECT (absent: the planner has not started), TOO_SMALL (shorter than the 64-byte header)
 * or SYS_ERROR (errno kept). On failure `r` is closed (safe to close again). Cost: 3 syscalls.
 */
traj_shm_status_t traj_shm_reader_open(traj_shm_reader_t *r, const char *name);

/** Unmap and close; idempotent. */
void traj_shm_reader_close(traj_shm_reader_t *r);

/**
 * The current sequence number (acquire load), to learn cheaply whether a new snapshot is due:
 * it changes on every publish. Odd while the writer is writing. r must be open.
 */
uint64_t traj_shm_reader_seq(const traj_shm_reader_t *r);

/**
 * Copy a consistent snapshot into points[0..points_cap) and *out, then validate it.
 * Returns OK (points and *out usable as a lat_traj_t), EMPTY (never published), BUSY (torn
 * every try: try again next cycle), a header status (BAD_MAGIC, BAD_VERSION, BAD_HEADER_BYTES,
 * BAD_CAPACITY, TOO_SMALL, BAD_COUNT), BUFFER_TOO_SMALL (count > points_cap), a content status
 * (NONFINITE, ZERO_SEGMENT, BAD_KAPPA with out->bad_index), or SYS_ERROR (a remap failed).
 * A torn copy is never returned as OK. *out is filled whenever the copy was consistent (also for
 * rejected content, so the log can name seq and time). `points` is scratch on failure.
 * Cost: O(count) copy + O(count) checks; at most TRAJ_SHM_SNAPSHOT_TRIES copies; no syscall
 * unless the object grew (fstat + mmap).
 */
traj_shm_status_t traj_shm_reader_snapshot(traj_shm_reader_t *r, lat_traj_point_t *points,
                                           uint32_t points_cap, traj_shm_snapshot_t *out);

#endif /* TRAJ_SHM_READER_H */
