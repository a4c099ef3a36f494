/* cycle_telemetry.c — see cycle_telemetry.h. */
#include "cycle_telemetry.h"

#include <string.h>

#include "fault_bits.h"

daemon_cycle_telemetry_traj_before_t cycle_telemetry_traj_before(const daemon_traj_input_t *ti,
                                                                 uint16_t faults_last_cycle)
{
    return (daemon_cycle_telemetry_traj_before_t){
        .seq_known = ti->seq_known,
        .seq_seen = ti->seq_seen,
        .stale = (faults_last_cycle & FAULT_TRAJ_STALE) != 0,
    };
}

void cycle_telemetry_publish(daemon_t *d, const app_cycle_output_t *out, uint64_t cycle_no,
                             int64_t start_ns, int64_t sent_ns)
{
    if (d->telemetry == NULL) {
        return;
    }
    const app_inputs_t *in = &d->cycle.inputs;
    const lat_state_t *s = app_inputs_sample(in);
    latctl_lcm_cycle_t c;
    memset(&c, 0, sizeof c);
    c.utime = start_ns / 1000;
    c.cycle = (int64_t)cycle_no;
    c.state = (int8_t)out->state;
    c.faults = out->faults;
    c.active = (int8_t)(out->state == CAN_STATE_ACTIVE); /* 0 or 1: fits */
    c.x_m = (double)s->x_mm * 1e-3;
    c.y_m = (double)s->y_mm * 1e-3;
    c.heading_rad = s->phi_rad;
    c.vx_m_s = s->vx_m_s;
    c.vy_m_s = s->vy_m_s;
    c.yaw_rate_rad_s = s->yaw_rate_rad_s;
    if (out->core_ran) {
        const lat_result_t *r = &out->result;
        c.flags = (int32_t)r->flags;
        c.pred_x_m = r->pred_x_m;
        c.pred_y_m = r->pred_y_m;
        c.pred_phi_rad = r->pred_phi_rad;
        memcpy(c.e, r->e, sizeof c.e);
        memcpy(c.k, r->k, sizeof c.k);
        c.k_r_1_m = r->k_r_1_m;
        c.match_index = (int32_t)r->match_index;
        c.delta_ff_rad = r->delta_ff_rad;
        c.delta_unlimited_rad = r->delta_unlimited_rad;
        c.delta_rad = r->delta_rad;
    } else {
        c.match_index = -1;
    }
    c.traj_seq = d->traj.have_good ? (int64_t)d->traj.good.id : 0;
    c.compute_ns = (int32_t)(sent_ns - start_ns);
    (void)telemetry_push_cycle(d->telemetry, &c);
}

void cycle_telemetry_traj_events(daemon_t *d, const daemon_cycle_telemetry_traj_before_t *before,
                                 uint16_t faults, int64_t now_mono_ns)
{
    if (d->telemetry == NULL) {
        return;
    }
    const daemon_traj_input_t *ti = &d->traj;
    const int64_t utime = now_mono_ns / 1000;
    if (ti->seq_known && (!before->seq_known || ti->seq_seen != before->seq_seen)) {
        const bool rejected = ti->latest_rejected;
        (void)telemetry_push_traj_event(
            d->telemetry, utime, (int64_t)ti->seq_seen,
            rejected ? 0 : (int32_t)ti->good.count,
            rejected ? LATCTL_LCM_TRAJ_EVENT_T_REJECTED : LATCTL_LCM_TRAJ_EVENT_T_ACCEPTED,
            rejected ? ti->latest_reject_reason : "");
    }
    if ((faults & FAULT_TRAJ_STALE) != 0 && !before->stale) {
        (void)telemetry_push_traj_event(d->telemetry, utime,
                                        ti->have_good ? (int64_t)ti->good.id : 0,
                                        ti->have_good ? (int32_t)ti->good.count : 0,
                                        LATCTL_LCM_TRAJ_EVENT_T_STALE, "");
    }
}
