/*
 * cycle.h — one control cycle of the daemon, as data: faults in, core, engage and state
 * machine, safety envelope, frames out.
 *
 *   bits = TABLE_INVALID (no table) | input timeouts (INTEGRATION_TIMEOUT for STEERING_STATUS
 *        and ADAS_REQUEST) | frame faults (checksum, range, counter) | what the loop saw
 *        (trajectory, bus, overrun, tx) | BAD_STATE carried from the last cycle's refused
 *        command | EPS_FAULT (engage.h: EPS TEMP/PERM_FAULT, a latched actuator mismatch)
 *   actuator monitor (actuator_monitor.h): the measured angle against the open-loop EPS model
 *        of the angles sent; a sustained mismatch latches the actuator fault
 *   the core runs when there is a table, a trajectory and the speed, yaw-rate and pose streams
 *   are fresh (so LAT_ERROR/HEADING_ERROR and the trace show the errors even while not
 *   steering); a sample the core refuses (reverse, non-finite) adds BAD_STATE. While not ACTIVE
 *   the core is held (lat_cycle_hold) at the hold angle — the measured road-wheel angle while
 *   STEERING_STATUS is fresh, else the last STEER_ANGLE — and runs with blend α = 0; once
 *   ACTIVE, α ramps to 1 over engage_blend_time (bumpless engage); a fresh measured angle feeds
 *   the core's actuator state
 *   state = app_faults_step(bits, vx ≥ engage speed && app_engage_allowed)  →  ACTIVE = (state ==
 *     ACTIVE)
 *   STEERING_CMD (through the envelope), LATCTL_STATUS and LATCTL_ENGAGE_STATUS are built
 *   (output.h says what STEER_ANGLE holds); a clamped command is what the core's history keeps
 * No I/O and no clock: the loop owns time, sockets and shm. O(core cycle).
 */
#ifndef APP_CYCLE_H
#define APP_CYCLE_H

#include <stdbool.h>
#include <stdint.h>

#include "actuator_monitor.h"
#include "app_core.h"
#include "app_frame.h"
#include "engage.h"
#include "faults.h"
#include "frame_rx.h"
#include "inputs.h"
#include "lat_table.h"
#include "lat_types.h"
#include "output.h"
#include "safety_envelope.h"
#include "vehicle_file.h"

typedef struct {
    const lat_vehicle_t *vehicle; /**< not owned; read-only */
    const lat_table_t *table;     /**< not owned; NULL means TABLE_INVALID */
    float dt_s;                   /**< nominal cycle time handed to the core */
    safety_limits_t limits;       /**< the envelope's, from the vehicle file; read-only */
    app_inputs_t inputs;
    app_frame_rx_t rx;
    app_faults_t faults;
    app_engage_t engage;
    app_actuator_monitor_t monitor;
    app_core_t core;              /**< the float or fixed core (app_core.h: APP_CORE_FIXED) */
    app_output_t out;
    uint32_t steering_seen;       /**< inputs.updates[STEERING] at the last cycle */
    uint16_t carried_faults;      /**< raised by this cycle, reported by the next */
} app_cycle_t;

typedef struct {
    can_latctl_state_t state;
    uint16_t faults;
    can_inactive_reason_t reason;
    float blend;               /**< α the core ran with */
    bool envelope_clamp;       /**< the envelope clamped this STEERING_CMD */
    float sent_angle_rad;      /**< STEER_ANGLE as sent */
    float actuator_residual_rad;
    bool core_ran;
    lat_result_t result;       /**< valid when core_ran, all zero when it did not run */
    app_frame_t steering; /**< STEERING_CMD to send */
    app_frame_t status;   /**< LATCTL_STATUS to send */
    app_frame_t engage_status; /**< LATCTL_ENGAGE_STATUS to send */
} app_cycle_output_t;

/**
 * Set up: state INIT, inputs unseen (timeout 3 × cycle_ns), counters reset, core reset, the
 * engage, override and monitor figures and the envelope's limits from `vf` (its vehicle and
 * integration parts, actuator_delay/lag). `vf` and `table` must outlive the cycle
 * (app_cycle_set_table swaps the table). Returns false when the figures cannot make an envelope or
 * a monitor (a parsed vehicle file always can).
 */
bool app_cycle_init(app_cycle_t *c, const vehicle_file_t *vf, const lat_table_t *table,
                    int64_t cycle_ns, int64_t hold_ns);

/**
 * Use another table from the next cycle on (NULL: TABLE_INVALID). The core's search state is
 * reset; its actuator state (last output, command history, road-wheel estimate) is kept, so
 * the rate limit and the augmented state carry on across the swap.
 */
void app_cycle_set_table(app_cycle_t *c, const lat_table_t *table);

/**
 * Run one cycle at now_ns (daemon clock). `traj` is the trajectory to follow (NULL: none);
 * `loop_faults` the bits the loop found (TRAJ_*, NO_TRAJ, BUS_ERROR, CYCLE_OVERRUN, TX_ERROR).
 */
void app_cycle_run(app_cycle_t *c, int64_t now_ns, const lat_traj_t *traj, uint16_t loop_faults,
                   app_cycle_output_t *out);

#endif /* APP_CYCLE_H */
