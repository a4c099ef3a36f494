/*
 * traj_input.h — the trajectory the controller follows, taken from the planner's shm object.
 *
 * Each cycle traj_input_poll looks at the object's sequence number (one load) and copies a
 * snapshot only when it changed. A snapshot that the reader accepts (consistent, valid content)
 * becomes the trajectory in use; one it rejects is logged with the reason and leaves the last
 * good trajectory in use. Faults, per cycle (traj_input_faults):
 *   NO_TRAJ       no good trajectory yet (no object, never published, or only bad content)
 *   TRAJ_INVALID  the newest publish was rejected (advisory while the last good one is fresh)
 *   TRAJ_STALE    the trajectory in use is older than stale_ns (0 disables the check)
 * Age = daemon clock now − publish time. In timer mode the publish time is the writer's
 * CLOCK_MONOTONIC stamp (same clock as the daemon's); in frame mode the daemon clock counts
 * samples, so a publish counts as made at the cycle that first saw it.
 * An object replaced by a new one (unlink + create) is not seen by an open mapping; while
 * nothing fresh arrives the object is reopened once per second.
 *
 * Memory: two point buffers of TRAJ_INPUT_MAX_POINTS (2 × 1 MiB) allocated once at init; the
 * view handed to the core points into one of them and stays valid until the next accepted
 * snapshot. Poll cost: O(1) without a new publish, O(count) copy + checks with one.
 */
#ifndef DAEMON_TRAJ_INPUT_H
#define DAEMON_TRAJ_INPUT_H

#include <stdbool.h>
#include <stdint.h>
#include <stdio.h>

#include "lat_types.h"
#include "traj_shm_reader.h"

/** Points a trajectory may have (a 6.5 km path at 0.1 m spacing). */
#define TRAJ_INPUT_MAX_POINTS 65536u

typedef struct {
    char name[256];               /**< shm name */
    int64_t stale_ns;             /**< 0 = never stale */
    bool publish_time_is_clock;   /**< timer mode: publish_time_ns is on the daemon clock */
    traj_shm_reader_t reader;
    lat_traj_point_t *buf[2];     /**< owned; [good_buf] backs `good` */
    unsigned good_buf;
    bool have_good;
    lat_traj_t good;              /**< the trajectory in use (valid when have_good) */
    int64_t good_published_ns;    /**< its publish time on the daemon clock */
    bool seq_known;
    uint64_t seq_seen;            /**< the last sequence number snapshotted (ok or rejected) */
    bool latest_rejected;
    const char *latest_reject_reason; /**< status name of the latest rejection (static) */
    int64_t last_open_try_ns;
    FILE *log;                    /**< where accept/reject lines go (may be NULL) */
} daemon_traj_input_t;

/**
 * Allocate the buffers and remember the settings; does not open the object (poll does).
 * False (errno ENOMEM) when the buffers cannot be allocated.
 */
bool traj_input_init(daemon_traj_input_t *ti, const char *shm_name, int64_t stale_ns,
                     bool publish_time_is_clock, FILE *log);

/** Free the buffers and close the object. */
void traj_input_close(daemon_traj_input_t *ti);

/** Open the object if needed, take a snapshot if its sequence changed. Never blocks. */
void traj_input_poll(daemon_traj_input_t *ti, int64_t now_ns);

/**
 * Install a snapshot the reader accepted: its points are in ti->buf[!good_buf]. Publish time
 * `published_ns` on the daemon clock. (Called by poll; public for the unit tests.)
 */
void traj_input_accept(daemon_traj_input_t *ti, const traj_shm_snapshot_t *snap,
                       int64_t published_ns);

/** Record that the newest publish (sequence `seq`) was rejected for `status`. */
void traj_input_reject(daemon_traj_input_t *ti, uint64_t seq, traj_shm_status_t status,
                       uint32_t bad_index);

/** NO_TRAJ / TRAJ_INVALID / TRAJ_STALE bits at now_ns. */
uint16_t traj_input_faults(const daemon_traj_input_t *ti, int64_t now_ns);

/** The trajectory to follow, or NULL when there is no good one or it is stale. */
const lat_traj_t *traj_input_view(const daemon_traj_input_t *ti, int64_t now_ns);

#endif /* DAEMON_TRAJ_INPUT_H */
