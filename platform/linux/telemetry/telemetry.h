/*
 * telemetry.h — per-cycle telemetry of latctld over LCM, off the control path.
 *
 * The cycle calls telemetry_push_*: a copy into a single-producer/single-consumer ring, O(1),
 * no system call, no lock, never blocks. A worker thread of this module drains the ring, encodes
 * the LCM messages (types in latctl_cycle.lcm, latctl_traj_event.lcm, C code generated at build
 * time by lcm-gen) and publishes them. When the worker falls behind the ring fills and further
 * records are dropped and counted (telemetry_dropped), so a slow network can never delay a cycle.
 *
 * Channels: TELEMETRY_CHANNEL_CYCLE ("LATCTL_CYCLE"), TELEMETRY_CHANNEL_TRAJ ("LATCTL_TRAJ").
 */
#ifndef LATCTL_TELEMETRY_H
#define LATCTL_TELEMETRY_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#include "latctl_lcm_cycle_t.h"
#include "latctl_lcm_traj_event_t.h"

#define TELEMETRY_CHANNEL_CYCLE "LATCTL_CYCLE"
#define TELEMETRY_CHANNEL_TRAJ "LATCTL_TRAJ"
#define TELEMETRY_REASON_MAX 96u

typedef struct telemetry telemetry_t;

/**
 * Open the LCM provider `url` (e.g. "udpm://239.255.76.67:7667?ttl=0" or "file:///tmp/x.lcmlog?mode=w")
 * and start the worker thread. Returns NULL and writes a one-line reason into err on failure.
 * Owns its memory until telemetry_close.
 */
telemetry_t *telemetry_open(const char *url, char *err, size_t err_len);

/** Queue one cycle record (copied). Never blocks; false when the ring was full (counted). */
bool telemetry_push_cycle(telemetry_t *tel, const latctl_lcm_cycle_t *cycle);

/** Queue one trajectory event; `reason` is copied and cut to TELEMETRY_REASON_MAX − 1 bytes. */
bool telemetry_push_traj_event(telemetry_t *tel, int64_t utime, int64_t seq, int32_t count,
                               int8_t kind, const char *reason);

/** Records dropped because the ring was full, and publishes LCM refused, since open. */
uint64_t telemetry_dropped(const telemetry_t *tel);
uint64_t telemetry_publish_errors(const telemetry_t *tel);

/** Drain what is queued, stop the worker, close LCM and free. NULL is allowed. */
void telemetry_close(telemetry_t *tel);

#endif /* LATCTL_TELEMETRY_H */
