/* cycle.c — one control cycle (see cycle.h). */
#include "cycle.h"

#include <math.h>
#include <string.h>

#include "fault_bits.h"
#include "lat_cycle.h"

#define TIMEOUT_CYCLES 3

void cycle_init(cycle_t *c, const lat_vehicle_t *vehicle, const lat_table_t *table,
                int64_t cycle_ns, int64_t hold_ns)
{
    memset(c, 0, sizeof *c);
    c->vehicle = vehicle;
    c->table = table;
    c->dt_s = (float)((double)cycle_ns * 1e-9);
    inputs_init(&c->inputs, TIMEOUT_CYCLES * cycle_ns);
    frame_rx_init(&c->rx);
    faults_init(&c->faults, hold_ns);
    lat_cycle_reset(&c->core);
    output_init(&c->out);
}

void cycle_set_table(cycle_t *c, const lat_table_t *table)
{
    c->table = table;
    /* forget the search state, but keep the last output: the rate limit goes on from the
     * angle actually commanded, so a reload while steering moves the wheel no faster */
    const float last_delta_rad = c->core.last_delta_rad;
    lat_cycle_reset(&c->core);
    c->core.last_delta_rad = last_delta_rad;
}

void cycle_run(cycle_t *c, int64_t now_ns, const lat_traj_t *traj, uint16_t loop_faults,
               cycle_output_t *out)
{
    const uint16_t timeouts = inputs_timeout_faults(&c->inputs, now_ns);
    uint16_t bits = (uint16_t)(timeouts | frame_rx_take_faults(&c->rx, timeouts) | loop_faults |
                               c->carried_faults);
    c->carried_faults = 0;
    if (c->table == NULL) {
        bits |= FAULT_TABLE_INVALID;
    }

    out->core_ran = c->table != NULL && traj != NULL && timeouts == 0;
    if (out->core_ran) {
        if (c->faults.state != CAN_STATE_ACTIVE) {
            /* not steering: anchor the core's rate limit at the angle STEER_ANGLE holds, so
             * the first active command is at most max_steer_rate·dt away from it */
            lat_cycle_hold(&c->core, c->out.last_active_angle_rad);
        }
        lat_cycle_run(&c->core, c->vehicle, c->table, traj, inputs_sample(&c->inputs), c->dt_s,
                      &out->result);
        if ((out->result.flags & (LAT_FLAG_REVERSE | LAT_FLAG_BAD_INPUT)) != 0) {
            bits |= FAULT_BAD_STATE;
        }
    } else {
        memset(&out->result, 0, sizeof out->result);
    }
    const bool engage_ok = out->core_ran && (out->result.flags & LAT_FLAG_BELOW_ENGAGE) == 0;
    out->state = faults_step(&c->faults, bits, engage_ok, now_ns);
    out->faults = bits;

    const can_latctl_status_t status = {
        out->state,
        bits,
        out->core_ran ? out->result.e[LAT_E_D] : NAN,
        out->core_ran ? out->result.e[LAT_E_PHI] : NAN,
    };
    const bool active = out->state == CAN_STATE_ACTIVE;
    if (!output_build(&c->out, active, out->result.delta_rad, &status, &out->steering,
                      &out->status)) {
        c->carried_faults |= FAULT_BAD_STATE;
    }
}
