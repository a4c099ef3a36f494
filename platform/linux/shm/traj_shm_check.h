/*
 * traj_shm_check.h — what can be wrong with a trajectory in shared memory (traj_shm.h), and the
 * pure checks that find it. The reader (traj_shm_reader.h) runs them on its private snapshot;
 * they never touch shared memory themselves.
 *
 * Content rules (a trajectory failing any of them is rejected as a whole):
 *  - header: magic "LTRJ", version TRAJ_SHM_VERSION, header_bytes 64, capacity in
 *    1..TRAJ_SHM_MAX_CAPACITY and within the object, 2 <= count <= capacity;
 *  - every x, y, θ, κ finite;
 *  - no zero-length segment: consecutive points at least TRAJ_SHM_MIN_SEGMENT_M apart (a
 *    duplicated point makes the path heading between them undefined);
 *  - |κ| <= TRAJ_SHM_MAX_KAPPA_1_M.
 */
#ifndef TRAJ_SHM_CHECK_H
#define TRAJ_SHM_CHECK_H

#include <stddef.h>
#include <stdint.h>

#include "traj_shm.h"

/** Largest capacity a reader maps: 1 Mi points = 16 MiB (a 100 km path at 0.1 m spacing). */
#define TRAJ_SHM_MAX_CAPACITY 0x100000u /* 2^20 */

/**
 * Shortest accepted segment, m. Catches duplicated points (and float noise around them) while
 * staying below the float32 resolution of any point within ±33 km of the origin (≤ 4 mm), so a
 * real path sampled at ≥ 1 cm is never refused.
 */
#define TRAJ_SHM_MIN_SEGMENT_M 1e-4f

/**
 * Largest accepted |κ|, 1/m: a 1 m radius. A passenger car's tightest turn is ≈ 0.2 1/m (5 m
 * radius); anything above 1 is a unit or sign bug in the planner, not a road.
 */
#define TRAJ_SHM_MAX_KAPPA_1_M 1.0f

typedef enum {
    TRAJ_SHM_OK = 0,
    TRAJ_SHM_EMPTY = 1,             /**< the writer has never published (seq == 0) */
    TRAJ_SHM_BUSY = 2,              /**< the writer kept writing during every snapshot try */
    TRAJ_SHM_NO_OBJECT = 3,         /**< no shm object of that name */
    TRAJ_SHM_SYS_ERROR = 4,         /**< a system call failed; errno tells which */
    TRAJ_SHM_TOO_SMALL = 5,         /**< the object is smaller than its header says */
    TRAJ_SHM_BAD_MAGIC = 6,
    TRAJ_SHM_BAD_VERSION = 7,
    TRAJ_SHM_BAD_HEADER_BYTES = 8,
    TRAJ_SHM_BAD_CAPACITY = 9,      /**< 0 or > TRAJ_SHM_MAX_CAPACITY */
    TRAJ_SHM_BAD_COUNT = 10,        /**< count < 2 or > capacity */
    TRAJ_SHM_BUFFER_TOO_SMALL = 11, /**< count > the caller's point buffer */
    TRAJ_SHM_NONFINITE = 12,        /**< a NaN or Inf in some point */
    TRAJ_SHM_ZERO_SEGMENT = 13,     /**< two consecutive points closer than the minimum */
    TRAJ_SHM_BAD_KAPPA = 14         /**< |κ| above the limit */
} traj_shm_status_t;

/** A static upper-case name for logs ("OK", "BAD_MAGIC", "ZERO_SEGMENT", ...). */
const char *traj_shm_status_name(traj_shm_status_t status);

/**
 * Check a header copy: magic, version, header_bytes, capacity (also against object_bytes, the
 * size of the shm object), then count. Returns the first failure in that order. O(1).
 */
traj_shm_status_t traj_shm_check_header(const traj_shm_header_t *header, size_t object_bytes);

/**
 * Check `count` points (count >= 2 is the caller's business): finite, no zero segment, |κ|
 * bounded. On failure *bad_index (if not NULL) is the first offending point (for a zero
 * segment, the second point of it). O(count).
 */
traj_shm_status_t traj_shm_check_points(const lat_traj_point_t *points, uint32_t count,
                                        uint32_t *bad_index);

#endif /* TRAJ_SHM_CHECK_H */
