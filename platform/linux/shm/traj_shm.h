/*
 * traj_shm.h — the trajectory shared-memory object written by the planner, read by latctld.
 *
 * A POSIX shm object (shm_open name, e.g. "/latctl_traj") holding one header followed by
 * `capacity` points. Little-endian, natively aligned, 64-byte header:
 *
 *   offset size field
 *   0      4    magic "LTRJ"
 *   4      2    version = 1
 *   6      2    header_bytes = 64
 *   8      4    capacity (points the object has room for)
 *   12     4    reserved, 0
 *   16     8    seq (uint64): a seqlock — odd while the writer is writing, even when stable;
 *               the writer increments it before and after every update
 *   24     4    count (points valid, 2..capacity)
 *   28     4    reserved, 0
 *   32     8    publish_time_ns (int64, CLOCK_MONOTONIC of the writer, for staleness)
 *   40     4    origin_x_mm (int32, map frame position of the local origin)
 *   44     4    origin_y_mm (int32)
 *   48     16   reserved, 0
 *   64     16·capacity   points: lat_traj_point_t {x, y, theta, kappa} float32, local frame
 *
 * Writer: seq += 1 (odd), release fence, write count/time/origin/points, release fence,
 * seq += 1 (even). Reader: s1 = seq (acquire); if odd retry; copy header fields and points;
 * acquire fence; s2 = seq; accept only if s1 == s2. Readers never write.
 */
#ifndef TRAJ_SHM_H
#define TRAJ_SHM_H

#include <stdint.h>

#include "lat_types.h"

#define TRAJ_SHM_MAGIC "LTRJ"
#define TRAJ_SHM_VERSION 1u
#define TRAJ_SHM_HEADER_BYTES 64u
#define TRAJ_SHM_DEFAULT_NAME "/latctl_traj"

typedef struct {
    char magic[4];
    uint16_t version;
    uint16_t header_bytes;
    uint32_t capacity;
    uint32_t reserved0;
    uint64_t seq;
    uint32_t count;
    uint32_t reserved1;
    int64_t publish_time_ns;
    int32_t origin_x_mm;
    int32_t origin_y_mm;
    uint8_t reserved2[16];
    lat_traj_point_t points[]; /* capacity entries */
} traj_shm_header_t;

_Static_assert(sizeof(traj_shm_header_t) == TRAJ_SHM_HEADER_BYTES, "shm header layout");

#endif /* TRAJ_SHM_H */
