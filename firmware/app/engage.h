/*
 * engage.h — whether the driver and the EPS let latctl steer: the ENGAGE switch, the EPS state,
 * the driver override, the latched EPS faults, the engage-error bounds and the engage blend.
 *
 * Per cycle, before the fault state machine (faults.h):
 *   app_engage_update     driver-torque timing (override / release), the EPS fault latches;
 *                     returns FAULT_EPS_FAULT while EPS_STATE is TEMP_FAULT, after a PERM_FAULT
 *                     (until restart), or while an actuator-monitor fault is latched (until the
 *                     driver switches ENGAGE off)
 *   app_engage_allowed    ENGAGE = 1, EPS_STATE READY or ACTIVE, no driver override, and — only to
 *                     begin steering, never to stop — |e_d| ≤ engage_max_lat_error and
 *                     |e_φ| ≤ engage_max_heading_error
 *   app_engage_blend_factor α for this cycle's core run: 0 until ACTIVE, then ramping to 1 over
 *                     engage_blend_time (the first ACTIVE cycle runs with α = 0)
 * and after it:
 *   app_engage_note_state the state the machine chose (ACTIVE starts the blend ramp)
 *   app_engage_reason     the LATCTL_ENGAGE_STATUS.INACTIVE_REASON of the cycle
 * Driver override: |DRIVER_TORQUE| above driver_torque_threshold continuously for
 * driver_override_time suspends steering (at the cycle that time is reached); it resumes once
 * the torque has stayed at or below the threshold for driver_release_time, through the bumpless
 * engage (cycle.h). ENGAGE = 0 stops steering in that same cycle.
 * Pure logic on the daemon clock (ns, non-decreasing); no I/O. Every call O(1).
 */
#ifndef APP_ENGAGE_H
#define APP_ENGAGE_H

#include <stdbool.h>
#include <stdint.h>

#include "can_frames.h"

typedef struct {
    float blend_time_s;          /**< ≥ 0; 0 = no blend (α = 1 from the first cycle on) */
    float max_lat_error_m;       /**< > 0 */
    float max_heading_error_rad; /**< > 0 */
    float torque_threshold_nm;   /**< > 0 */
    int64_t override_ns;         /**< ≥ 0 */
    int64_t release_ns;          /**< ≥ 0 */
} app_engage_params_t;

/** The vehicle's word this cycle (latest STEERING_STATUS / ADAS_REQUEST, the core's errors). */
typedef struct {
    bool engage;
    can_eps_state_t eps_state;
    float driver_torque_nm;
    bool errors_known;           /**< the core ran: e_d_m / e_phi_rad are this cycle's */
    float e_d_m, e_phi_rad;
} app_engage_inputs_t;

typedef struct {
    app_engage_params_t p;
    bool perm_fault;       /**< EPS_STATE PERM_FAULT seen since init: never cleared */
    bool actuator_fault;   /**< latched by app_engage_latch_actuator_fault until ENGAGE falls */
    bool engage_last;      /**< ENGAGE of the previous cycle */
    bool torque_seen;
    bool torque_high;      /**< |torque| > threshold in the current run */
    int64_t torque_since_ns; /**< start of the current high / low run */
    bool overriding;       /**< suspended by the driver */
    bool active;           /**< the last state was ACTIVE */
    int64_t active_since_ns;
} app_engage_t;

/** Start: nothing latched, no override, not active. */
void app_engage_init(app_engage_t *e, const app_engage_params_t *p);

/** The cycle's torque timing and latches (see above). Returns FAULT_EPS_FAULT or 0. */
uint16_t app_engage_update(app_engage_t *e, const app_engage_inputs_t *in, int64_t now_ns);

/** The actuator monitor found a sustained mismatch: latch it (FAULT_EPS_FAULT). */
void app_engage_latch_actuator_fault(app_engage_t *e);

/** May steer as far as the driver and the EPS are concerned; `was_active`: the last state. */
bool app_engage_allowed(const app_engage_t *e, const app_engage_inputs_t *in, bool was_active);

/** True while suspended by the driver (torque high, or the release time still running). */
bool app_engage_overridden(const app_engage_t *e);

/** α ∈ [0, 1] for the core run of the cycle at now_ns. */
float app_engage_blend_factor(const app_engage_t *e, int64_t now_ns);

/** The state the machine chose this cycle. */
void app_engage_note_state(app_engage_t *e, can_latctl_state_t state, int64_t now_ns);

/** What app_engage_reason needs besides the engage state. */
typedef struct {
    can_latctl_state_t state;
    uint16_t faults;        /**< this cycle's FAULTS */
    bool hold_done;         /**< app_faults_hold_done */
    bool speed_ok;          /**< the core ran and vx ≥ the engage speed */
} app_engage_situation_t;

/** The INACTIVE_REASON: NONE when ACTIVE, else the first that applies in the DBC's order. */
can_inactive_reason_t app_engage_reason(const app_engage_t *e, const app_engage_inputs_t *in,
                                        const app_engage_situation_t *s);

/** The DBC VAL_ name of an INACTIVE_REASON ("NONE", "DRIVER_OVERRIDE", ...), "?" if unknown. */
const char *app_engage_reason_name(can_inactive_reason_t reason);

#endif /* APP_ENGAGE_H */
