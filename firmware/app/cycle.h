/*
 * cycle.h — one control cycle of the daemon, as data: faults in, core, state machine, frames out.
 *
 *   bits = TABLE_INVALID (no table) | input timeouts | frame faults (checksum, range, counter)
 *        | what the loop saw (trajectory, bus, overrun, tx) | BAD_STATE carried from the last
 *        cycle's refused command
 *   the core runs when there is a table, a trajectory and all three input streams are fresh
 *   (so LAT_ERROR/HEADING_ERROR and the trace show the errors even while not steering); a
 *   sample the core refuses (reverse, non-finite) adds BAD_STATE. While not ACTIVE the core's
 *   rate limit is anchored at the held STEER_ANGLE each cycle, so engaging is bumpless: the
 *   first active command is within max_steer_rate·dt of the held angle and ramps from there
 *   state = faults_step(bits, vx ≥ engage speed)  →  ACTIVE = (state == ACTIVE)
 *   STEERING_CMD and LATCTL_STATUS are built (output.h says what STEER_ANGLE holds)
 * No I/O and no clock: the loop owns time, sockets and shm. O(core cycle).
 */
#ifndef CYCLE_H
#define CYCLE_H

#include <linux/can.h>
#include <stdbool.h>
#include <stdint.h>

#include "faults.h"
#include "frame_rx.h"
#include "inputs.h"
#include "lat_table.h"
#include "lat_types.h"
#include "output.h"

typedef struct {
    const lat_vehicle_t *vehicle; /**< not owned; read-only */
    const lat_table_t *table;     /**< not owned; NULL means TABLE_INVALID */
    float dt_s;                   /**< nominal cycle time handed to the core */
    inputs_t inputs;
    frame_rx_t rx;
    faults_t faults;
    lat_ctx_t core;
    output_t out;
    uint16_t carried_faults;      /**< raised by this cycle, reported by the next */
} cycle_t;

typedef struct {
    can_latctl_state_t state;
    uint16_t faults;
    bool core_ran;
    lat_result_t result;       /**< valid when core_ran */
    struct can_frame steering; /**< STEERING_CMD to send */
    struct can_frame status;   /**< LATCTL_STATUS to send */
} cycle_output_t;

/**
 * Set up: state INIT, inputs unseen (timeout 3 × cycle_ns), counters reset, core reset.
 * `vehicle` and `table` must outlive the cycle (cycle_set_table swaps the table).
 */
void cycle_init(cycle_t *c, const lat_vehicle_t *vehicle, const lat_table_t *table,
                int64_t cycle_ns, int64_t hold_ns);

/**
 * Use another table from the next cycle on (NULL: TABLE_INVALID). The core's search state is
 * reset; its last output is kept, so the rate limit carries on across the swap.
 */
void cycle_set_table(cycle_t *c, const lat_table_t *table);

/**
 * Run one cycle at now_ns (daemon clock). `traj` is the trajectory to follow (NULL: none);
 * `loop_faults` the bits the loop found (TRAJ_*, NO_TRAJ, BUS_ERROR, CYCLE_OVERRUN, TX_ERROR).
 */
void cycle_run(cycle_t *c, int64_t now_ns, const lat_traj_t *traj, uint16_t loop_faults,
               cycle_output_t *out);

#endif /* CYCLE_H */
