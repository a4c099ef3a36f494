/*
 * faults.h — the engagement state machine: may the controller steer this cycle?
 *
 *   INIT ──first fault-free cycle──► READY ──good for hold_ns and vx ≥ engage──► ACTIVE
 *     │                               ▲  │                                          │
 *     │ non-waiting fault             │  └──────────── any fault ──────────────┐    │
 *     ▼                               │                                         ▼    ▼
 *   FAULT ──── faults clear ──────────┘ (the good-input clock starts)          FAULT
 *
 * - INIT: since start the daemon has not yet had one fault-free cycle. While it only waits for
 *   first data (timeouts of never-received streams, NO_TRAJ) it stays INIT and FAULTS names
 *   what is missing; any other fault (bad checksum, table, bus...) makes it FAULT.
 * - READY: no fault, but either the inputs have not yet been good for hold_ns continuously, or
 *   the caller says it may not engage (vx below the engage speed, ENGAGE = 0, EPS not ready,
 *   driver override, errors too large to engage: engage.h). ACTIVE = 0.
 * - ACTIVE: steering. ACTIVE = 1.
 * - FAULT: at least one fault bit this cycle. ACTIVE = 0 in the very cycle the fault is seen.
 *   Leaving FAULT goes through READY, and ACTIVE needs hold_ns of fault-free cycles again.
 * Advisory bits (FAULT_ADVISORY_MASK) are reported but do not count as faults: TRAJ_INVALID only
 * says the newest publish was rejected while the last good trajectory is still fresh (when it
 * ages out TRAJ_STALE is the fault).
 *
 * Pure logic: no clock, no I/O. Time is whatever the caller counts in (the daemon clock).
 */
#ifndef APP_FAULTS_H
#define APP_FAULTS_H

#include <stdbool.h>
#include <stdint.h>

#include "can_frames.h"
#include "fault_bits.h"


/** Faults that mean "still waiting for the first data" while in INIT. */
#define FAULT_WAITING_MASK                                                                     \
    ((uint16_t)FAULT_SPEED_TIMEOUT | (uint16_t)FAULT_YAW_RATE_TIMEOUT |                        \
     (uint16_t)FAULT_POSE_TIMEOUT | (uint16_t)FAULT_NO_TRAJ | (uint16_t)FAULT_INTEGRATION_TIMEOUT)

/** Bits reported in FAULTS that do not by themselves stop steering. */
#define FAULT_ADVISORY_MASK ((uint16_t)FAULT_TRAJ_INVALID)

/** Default good-input time before (re-)engaging, ns (documented in
 *  platform/linux/daemon/README.md). */
#define FAULTS_DEFAULT_HOLD_NS 500000000ll

typedef struct {
    int64_t hold_ns;       /**< fault-free time needed before ACTIVE */
    can_latctl_state_t state;
    bool good_since_valid; /**< false while faulted (or before the first fault-free cycle) */
    int64_t good_since_ns; /**< time of the first fault-free cycle of the current good run */
} app_faults_t;

/** Start in INIT. hold_ns ≥ 0. */
void app_faults_init(app_faults_t *fm, int64_t hold_ns);

/**
 * Advance one cycle. `bits` are all FAULTS bits of this cycle, `engage_speed_ok` whether
 * everything but the faults allows steering (vx ≥ the engage speed and engage.h's conditions),
 * `now_ns` the cycle's time (non-decreasing). Returns the new state;
 * ACTIVE=1 exactly when it returns CAN_STATE_ACTIVE. O(1).
 */
can_latctl_state_t app_faults_step(app_faults_t *fm, uint16_t bits, bool engage_speed_ok,
                                   int64_t now_ns);

/** True once the fault-free inputs have lasted hold_ns at now_ns (READY may become ACTIVE). */
bool app_faults_hold_done(const app_faults_t *fm, int64_t now_ns);

/** "INIT", "READY", "ACTIVE", "FAULT". */
const char *latctl_state_name(can_latctl_state_t state);

#endif /* APP_FAULTS_H */
