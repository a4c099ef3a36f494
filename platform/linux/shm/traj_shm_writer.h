/*
 * traj_shm_writer.h — the write side of the trajectory shared memory (layout and seqlock in
 * traj_shm.h), for the planner side, tools and tests. One writer per object.
 *
 * The writer does not judge content (the reader does, so tests can publish bad trajectories);
 * it only refuses a count the object has no room for.
 */
#ifndef TRAJ_SHM_WRITER_H
#define TRAJ_SHM_WRITER_H

#include <stddef.h>
#include <stdint.h>

#include "traj_shm.h"
#include "traj_shm_check.h"

typedef struct {
    int fd;                    /**< -1 when closed */
    traj_shm_header_t *header; /**< the read-write mapping, NULL when closed */
    size_t map_bytes;
} traj_shm_writer_t;

/**
 * Create shm object `name` (mode 0644), or open an existing one, with room for at least
 * `capacity` points (1..TRAJ_SHM_MAX_CAPACITY). An existing valid object keeps its sequence
 * number (readers see a continuation; an odd one left by a writer that died mid-update is
 * stepped over at the next publish) and is grown if it is smaller — never shrunk, because a
 * reader mapping past the end of a shrunk object would fault (SIGBUS). A new or invalid one is
 * initialised with seq = 0 and count = 0 (readers see EMPTY). Returns OK, BAD_CAPACITY or
 * SYS_ERROR (errno kept); on failure `w` is closed. Cost: a few syscalls.
 */
traj_shm_status_t traj_shm_writer_open(traj_shm_writer_t *w, const char *name, uint32_t capacity);

/** Points the open object has room for. */
uint32_t traj_shm_writer_capacity(const traj_shm_writer_t *w);

/**
 * Publish `count` points (copied) with their local origin and a publish time (CLOCK_MONOTONIC
 * ns, for the reader's staleness check) under the seqlock: seq odd, write, seq even.
 * Returns OK, or BAD_COUNT when count > capacity (nothing written). count < 2 is written
 * (the reader will reject it). O(count), no syscall, never blocks.
 */
traj_shm_status_t traj_shm_writer_publish(traj_shm_writer_t *w, const lat_traj_point_t *points,
                                          uint32_t count, int32_t origin_x_mm, int32_t origin_y_mm,
                                          int64_t publish_time_ns);

/** Unmap and close (the object stays for readers); idempotent. */
void traj_shm_writer_close(traj_shm_writer_t *w);

/** Remove the object name (open mappings stay valid). Returns OK, NO_OBJECT or SYS_ERROR. */
traj_shm_status_t traj_shm_unlink(const char *name);

#endif /* TRAJ_SHM_WRITER_H */
