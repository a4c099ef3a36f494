/* cycle.c — one control cycle (see cycle.h). */
#include "cycle.h"

#include <math.h>
#include <string.h>

#include "fault_bits.h"

#define TIMEOUT_CYCLES 3

/** The streams the core needs (the integration streams only gate engaging). */
#define CORE_TIMEOUTS                                                                          \
    ((uint16_t)FAULT_SPEED_TIMEOUT | (uint16_t)FAULT_YAW_RATE_TIMEOUT |                        \
     (uint16_t)FAULT_POSE_TIMEOUT)

/* A vehicle-file time in ns, rounded to the µs: 0.1 s is float32 0.100000001, which would make
 * "at least 0.1 s" one 10 ms cycle late. */
static int64_t seconds_to_ns(float s)
{
    return (int64_t)llround((double)s * 1e6) * 1000;
}

bool app_cycle_init(app_cycle_t *c, const vehicle_file_t *vf, const lat_table_t *table,
                    int64_t cycle_ns, int64_t hold_ns)
{
    (void)memset(c, 0, sizeof *c);
    c->vehicle = &vf->vehicle;
    c->table = table;
    c->dt_s = (float)((double)cycle_ns * 1e-9);
    app_inputs_init(&c->inputs, TIMEOUT_CYCLES * cycle_ns);
    app_frame_rx_init(&c->rx);
    app_faults_init(&c->faults, hold_ns);
    const vehicle_integration_t *vi = &vf->integration;
    const app_engage_params_t ep = {
        .blend_time_s = vi->engage_blend_time_s,
        .max_lat_error_m = vi->engage_max_lat_error_m,
        .max_heading_error_rad = vi->engage_max_heading_error_rad,
        .torque_threshold_nm = vi->driver_torque_threshold_nm,
        .override_ns = seconds_to_ns(vi->driver_override_time_s),
        .release_ns = seconds_to_ns(vi->driver_release_time_s),
    };
    app_engage_init(&c->engage, &ep);
    app_core_reset(&c->core);
    app_output_init(&c->out);
    const lat_vehicle_t *v = &vf->vehicle;
    const safety_vehicle_t sv = {
        .a_m = v->a_m, .b_m = v->b_m, .cf_n_rad = v->cf_n_rad, .cr_n_rad = v->cr_n_rad,
        .m_kg = v->m_kg, .max_lat_accel_m_s2 = vi->max_lat_accel_m_s2,
        .max_lat_jerk_m_s3 = vi->max_lat_jerk_m_s3, .max_steer_rad = v->max_steer_rad,
        .max_steer_rate_rad_s = v->max_steer_rate_rad_s, .cycle_s = c->dt_s,
        .angle_lsb_rad = (float)can_steer_angle_lsb_rad(),
    };
    return safety_limits_init(&c->limits, &sv) &&
           app_actuator_monitor_init(&c->monitor, vf->actuator_delay_s, vf->actuator_lag_s, c->dt_s,
                                     vi->actuator_mismatch_tolerance_rad,
                                     vi->actuator_mismatch_time_s);
}

void app_cycle_set_table(app_cycle_t *c, const lat_table_t *table)
{
    c->table = table;
    /* forget the search state (the match belongs to the old table's run), but keep the
     * actuator state — the last output, the command history and the road-wheel estimate are
     * facts about the wheel, not about the gains — so the rate limit and the augmented state go
     * on from the angles actually commanded and a reload while steering moves nothing */
    app_core_forget_search(&c->core);
}

void app_cycle_run(app_cycle_t *c, int64_t now_ns, const lat_traj_t *traj, uint16_t loop_faults,
                   app_cycle_output_t *out)
{
    const app_inputs_t *in = &c->inputs;
    const uint16_t timeouts = app_inputs_timeout_faults(in, now_ns);
    uint16_t bits = (uint16_t)(timeouts | app_frame_rx_take_faults(&c->rx, timeouts) | loop_faults |
                               c->carried_faults);
    c->carried_faults = 0;
    if (c->table == NULL) {
        bits |= FAULT_TABLE_INVALID;
    }
    const bool fresh = in->updates[INPUT_STREAM_STEERING] != c->steering_seen;
    c->steering_seen = in->updates[INPUT_STREAM_STEERING];
    const bool steering_live =
        in->seen[INPUT_STREAM_STEERING] && now_ns - in->last_ns[INPUT_STREAM_STEERING] <= in->timeout_ns;
    const float measured_rad = in->steering.road_wheel_angle_rad;
    const float hold_rad = steering_live ? measured_rad : app_output_last_angle_rad(&c->out);
    const bool was_active = c->faults.state == CAN_STATE_ACTIVE;

    if (app_actuator_monitor_check(&c->monitor, fresh, measured_rad, now_ns)) {
        app_engage_latch_actuator_fault(&c->engage);
    }
    app_engage_inputs_t ei = {
        .engage = in->engage,
        .eps_state = in->steering.eps_state,
        .driver_torque_nm = in->steering.driver_torque_nm,
    };
    bits |= app_engage_update(&c->engage, &ei, now_ns);

    out->core_ran = c->table != NULL && traj != NULL && (timeouts & CORE_TIMEOUTS) == 0u;
    out->blend = app_engage_blend_factor(&c->engage, now_ns);
    if (out->core_ran) {
        if (!was_active) {
            /* not steering: the core starts from where the wheel is, so the first active
             * command is at most max_steer_rate·dt away from the angle STEER_ANGLE echoes */
            app_core_hold(&c->core, hold_rad);
        }
        const app_core_inputs_t ci = {out->blend, fresh, measured_rad};
        app_core_run(&c->core, c->vehicle, c->table, traj, app_inputs_sample(in), c->dt_s, &ci,
                     &out->result);
        if ((out->result.flags & (LAT_FLAG_REVERSE | LAT_FLAG_BAD_INPUT)) != 0) {
            bits |= FAULT_BAD_STATE;
        }
        ei.errors_known = true;
        ei.e_d_m = out->result.e[LAT_E_D];
        ei.e_phi_rad = out->result.e[LAT_E_PHI];
    } else {
        (void)memset(&out->result, 0, sizeof out->result);
    }
    const bool speed_ok = out->core_ran && (out->result.flags & LAT_FLAG_BELOW_ENGAGE) == 0;
    const bool allowed = speed_ok && app_engage_allowed(&c->engage, &ei, was_active);
    out->state = app_faults_step(&c->faults, bits, allowed, now_ns);
    out->faults = bits;
    app_engage_note_state(&c->engage, out->state, now_ns);
    const app_engage_situation_t situation = {out->state, bits,
                                              app_faults_hold_done(&c->faults, now_ns), speed_ok};
    out->reason = app_engage_reason(&c->engage, &ei, &situation);
    out->actuator_residual_rad = c->monitor.residual_rad;

    const bool active = out->state == CAN_STATE_ACTIVE;
    const can_latctl_status_t status = {
        out->state,
        bits,
        out->core_ran ? out->result.e[LAT_E_D] : NAN,
        out->core_ran ? out->result.e[LAT_E_PHI] : NAN,
    };
    can_latctl_engage_status_t engage_status = {
        .reason = out->reason,
        .engage_blend = active ? out->blend : 0.0f,
        .actuator_residual_rad = out->actuator_residual_rad,
    };
    const app_output_cmd_t cmd = {active, out->result.delta_rad, hold_rad,
                                  app_inputs_sample(in)->vx_m_s,
                                  app_inputs_sample(in)->yaw_rate_rad_s};
    const app_output_sent_t sent = app_output_build(&c->out, &c->limits, &cmd, &status,
                                                    &engage_status, &out->steering, &out->status,
                                                    &out->engage_status);
    out->envelope_clamp = sent.clamped;
    out->sent_angle_rad = sent.sent_rad;
    if (sent.refused) {
        c->carried_faults |= FAULT_BAD_STATE;
    }
    if (active && !sent.refused) {
        if (sent.clamped) {
            /* the core's history must hold what went on the bus (as its own limits do), or
             * its next increment would start from an angle never sent */
            app_core_take_sent(&c->core, c->table, sent.sent_rad);
        }
        app_actuator_monitor_follow(&c->monitor, sent.sent_rad);
    } else {
        app_actuator_monitor_restart(&c->monitor);
    }
}
