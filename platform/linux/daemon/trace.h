/*
 * trace.h — the per-cycle CSV trace (--trace FILE.csv), for the test harness and tuning.
 *
 * Header: time_s,state,faults,delta,delta_ff,e_d,e_d_dot,e_phi,e_phi_dot,k_r,k1,k2,k3,k4,
 *         index,flags,vx
 * time_s is the daemon clock since start (frame mode: closed samples × cycle time); state and
 * faults are the LATCTL_STATUS values; the next 13 columns are latctl-step's output columns
 * (%.9g floats), "nan" in a cycle the core did not run (no sample or no trajectory); vx is the
 * sample's longitudinal speed (nan before the first VEHICLE_SPEED).
 *
 * Rows go into a 256 KiB stdio buffer flushed by trace_flush, which the loop calls after the
 * cycle's frames are sent (about once a second), so a slow disk delays at most the idle time.
 */
#ifndef DAEMON_TRACE_H
#define DAEMON_TRACE_H

#include <stdbool.h>
#include <stdint.h>
#include <stdio.h>

#include "lat_types.h"

typedef struct {
    FILE *f;       /**< NULL: tracing off, every call is a no-op */
    char *buf;     /**< the stdio buffer, owned */
    uint32_t rows_since_flush;
    bool failed;   /**< a write failed (reported once) */
} daemon_trace_t;

/** Open `path` (NULL: off) and write the header. False with errno set when it cannot. */
bool trace_open(daemon_trace_t *tr, const char *path);

/** The engage and envelope figures of a row (LATCTL_ENGAGE_STATUS and the angle sent). */
typedef struct {
    unsigned reason;          /**< INACTIVE_REASON */
    float blend;              /**< α the core ran with */
    bool clamp;               /**< the envelope clamped this STEERING_CMD */
    float steer_angle_rad;    /**< STEER_ANGLE as sent */
    float act_residual_rad;   /**< the actuator monitor's residual */
} daemon_trace_engage_t;

/**
 * Append one row. `result` NULL when the core did not run; `vx_m_s` may be NAN. Never blocks
 * unless the 256 KiB buffer is full.
 */
void trace_row(daemon_trace_t *tr, double time_s, unsigned state, uint16_t faults,
               const lat_result_t *result, float vx_m_s, const daemon_trace_engage_t *eng);

/** Write buffered rows out when at least `every_rows` rows are waiting (0: always). */
void trace_flush(daemon_trace_t *tr, uint32_t every_rows);

/** Flush and close. Returns false when any write failed. */
bool trace_close(daemon_trace_t *tr);

#endif /* DAEMON_TRACE_H */
