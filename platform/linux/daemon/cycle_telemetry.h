/*
 * cycle_telemetry.h — what one latctld cycle tells the LCM telemetry (platform/linux/telemetry/).
 *
 * The loop calls these after the cycle's frames are sent: they fill the LCM records from the
 * daemon's state and queue them (telemetry_push_*: a copy, no system call, never blocks). Both
 * are no-ops when --lcm is off (d->telemetry == NULL).
 */
#ifndef DAEMON_CYCLE_TELEMETRY_H
#define DAEMON_CYCLE_TELEMETRY_H

#include <stdint.h>

#include "daemon.h"

/** Snapshot of the trajectory input taken before traj_input_poll, to see what the poll did. */
typedef struct {
    bool seq_known;
    uint64_t seq_seen;
    bool stale;
} daemon_cycle_telemetry_traj_before_t;

daemon_cycle_telemetry_traj_before_t cycle_telemetry_traj_before(const daemon_traj_input_t *ti,
                                                                 uint16_t faults_last_cycle);

/**
 * Queue this cycle's LATCTL_CYCLE record: `cycle_no` counts cycles since start, `start_ns` and
 * `sent_ns` are CLOCK_MONOTONIC at the cycle's start and after its frames were written.
 */
void cycle_telemetry_publish(daemon_t *d, const app_cycle_output_t *out, uint64_t cycle_no,
                             int64_t start_ns, int64_t sent_ns);

/** Queue LATCTL_TRAJ events: a snapshot accepted or rejected this cycle, or gone stale. */
void cycle_telemetry_traj_events(daemon_t *d, const daemon_cycle_telemetry_traj_before_t *before,
                                 uint16_t faults, int64_t now_mono_ns);

#endif /* DAEMON_CYCLE_TELEMETRY_H */
