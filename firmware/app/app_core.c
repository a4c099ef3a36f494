/* app_core.c — the float or the fixed-point core behind one interface (see app_core.h). */
#include "app_core.h"

#include <string.h>

#if APP_CORE_FIXED

#include "latq_actuator.h"
#include "latq_cycle.h"
#include "latq_fixed.h"
#include "latq_traj.h"
#include "latq_vehicle.h"

/* Q value → float: exact scaling by a power of two (the int → float conversion rounds above
 * 2^24, identically on every target) */
static float q_to_f(int32_t v, unsigned frac)
{
    return (float)v * (1.0f / (float)(1u << (frac > 30u ? 30u : frac))) *
           (frac > 30u ? 1.0f / (float)(1u << (frac - 30u)) : 1.0f);
}

static int32_t f_to_q(float x, unsigned frac)
{
    int32_t q = 0;
    (void)latq_from_f32_i32(x, frac, &q); /* 0 for a value outside the format */
    return q;
}

void app_core_reset(app_core_t *c)
{
    latq_cycle_reset(&c->ctx);
}

void app_core_forget_search(app_core_t *c)
{
    const latq_ctx_t kept = c->ctx;
    latq_cycle_reset(&c->ctx);
    c->ctx.last_delta_q24 = kept.last_delta_q24;
    c->ctx.act_delta_q28 = kept.act_delta_q28;
    c->ctx.act_pred_q28 = kept.act_pred_q28;
    (void)memcpy(c->ctx.cmd_hist_q28, kept.cmd_hist_q28, sizeof c->ctx.cmd_hist_q28);
    c->table_src = NULL; /* the next run converts the new table */
}

void app_core_hold(app_core_t *c, float angle_rad)
{
    latq_cycle_hold(&c->ctx, f_to_q(angle_rad, LATQ_DELTA_FRAC));
}

static void convert(app_core_t *c, const lat_vehicle_t *vehicle, const lat_table_t *table,
                    const lat_traj_t *traj)
{
    if (vehicle != c->vehicle_src || table != c->table_src) {
        c->vehicle_src = vehicle;
        c->table_src = table;
        c->converted_ok = latq_vehicle_init(vehicle, &c->vehicle) &&
                          latq_table_init(table, c->gains_q24, APP_CORE_MAX_GAINS, &c->table);
    }
    if (traj->points != c->traj_src || traj->id != c->traj_src_id ||
        traj->count != c->traj_src_count) {
        c->traj_src = traj->points;
        c->traj_src_id = traj->id;
        c->traj_src_count = traj->count;
        c->traj_ok = latq_traj_init(traj, c->points, APP_CORE_MAX_POINTS, &c->traj, NULL) ==
                     LATQ_TRAJ_OK;
    }
}

void app_core_run(app_core_t *c, const lat_vehicle_t *vehicle, const lat_table_t *table,
                  const lat_traj_t *traj, const lat_state_t *state, float dt_s,
                  const app_core_inputs_t *in, lat_result_t *out)
{
    convert(c, vehicle, table, traj);
    (void)memset(out, 0, sizeof *out);
    if (!c->converted_ok || !c->traj_ok) {
        out->delta_rad = q_to_f(c->ctx.last_delta_q24, LATQ_DELTA_FRAC);
        out->flags = LAT_FLAG_BAD_INPUT;
        return;
    }
    c->ctx.blend_q30 = f_to_q(in->blend, LATQ_UNIT_FRAC);
    c->ctx.measured_valid = in->measured_valid;
    c->ctx.measured_delta_q28 = f_to_q(in->measured_rad, LATQ_ANGLE_FRAC);
    latq_result_t r;
    (void)latq_cycle_run(&c->ctx, &c->vehicle, &c->table, &c->traj, state, dt_s, &r);
    out->delta_rad = q_to_f(r.delta_q24, LATQ_DELTA_FRAC);
    out->delta_unlimited_rad = q_to_f(r.delta_unlimited_q24, LATQ_DELTA_FRAC);
    out->delta_ff_rad = q_to_f(r.delta_ff_q24, LATQ_DELTA_FRAC);
    out->e[LAT_E_D] = q_to_f(r.e_d_q16, LATQ_POS_FRAC);
    out->e[LAT_E_D_DOT] = q_to_f(r.e_d_dot_q20, LATQ_SPEED_FRAC);
    out->e[LAT_E_PHI] = q_to_f(r.e_phi_q29, LATQ_RAD_FRAC);
    out->e[LAT_E_PHI_DOT] = q_to_f(r.e_phi_dot_q24, LATQ_RATE_FRAC);
    out->k_r_1_m = q_to_f(r.k_r_q28, LATQ_KAPPA_FRAC);
    out->n_gains = r.n_gains;
    for (uint32_t i = 0; i < r.n_gains && i < LAT_MAX_GAINS; i++) {
        out->k[i] = q_to_f(r.k_q24[i], LATQ_GAIN_FRAC);
    }
    out->preview_index = r.preview_index;
    out->act_pred_rad = q_to_f(r.act_pred_q28, LATQ_ANGLE_FRAC);
    out->act_delta_rad = q_to_f(r.act_delta_q28, LATQ_ANGLE_FRAC);
    out->pred_x_m = q_to_f(r.pred_x_q16, LATQ_POS_FRAC);
    out->pred_y_m = q_to_f(r.pred_y_q16, LATQ_POS_FRAC);
    out->match_index = r.match_index;
    out->flags = r.flags;
}

void app_core_take_sent(app_core_t *c, const lat_table_t *table, float sent_rad)
{
    (void)table; /* the converted one carries the same actuator model */
    const int32_t u_q28 = f_to_q(sent_rad, LATQ_ANGLE_FRAC);
    c->ctx.last_delta_q24 = f_to_q(sent_rad, LATQ_DELTA_FRAC);
    c->ctx.cmd_hist_q28[0] = u_q28;
    if (c->table.method != LAT_METHOD_DARE_ACTUATOR) {
        c->ctx.act_pred_q28 = u_q28;
    } else if (c->table.act_m == 0u) {
        const latq_actuator_model_t model = {c->table.act_phi_q30, c->table.act_g0_q30,
                                             c->table.act_g1_q30, 0u};
        int32_t before[LAT_MAX_DELAY_STATES];
        for (uint32_t i = 0; i < LAT_MAX_DELAY_STATES; i++) {
            before[i] = i + 1u < LAT_MAX_DELAY_STATES ? c->ctx.cmd_hist_q28[i + 1u] : 0;
        }
        uint32_t sat = 0;
        c->ctx.act_pred_q28 = latq_actuator_next_q28(&model, c->ctx.act_delta_q28, u_q28, before,
                                                     &sat);
    }
}

#else /* the float core */

#include "lat_cycle.h"

void app_core_reset(app_core_t *c)
{
    lat_cycle_reset(&c->ctx);
}

void app_core_forget_search(app_core_t *c)
{
    const lat_ctx_t kept = c->ctx;
    lat_cycle_reset(&c->ctx);
    c->ctx.last_delta_rad = kept.last_delta_rad;
    c->ctx.act_delta_rad = kept.act_delta_rad;
    c->ctx.act_pred_rad = kept.act_pred_rad;
    (void)memcpy(c->ctx.cmd_hist_rad, kept.cmd_hist_rad, sizeof c->ctx.cmd_hist_rad);
}

void app_core_hold(app_core_t *c, float angle_rad)
{
    lat_cycle_hold(&c->ctx, angle_rad);
}

void app_core_run(app_core_t *c, const lat_vehicle_t *vehicle, const lat_table_t *table,
                  const lat_traj_t *traj, const lat_state_t *state, float dt_s,
                  const app_core_inputs_t *in, lat_result_t *out)
{
    c->ctx.blend = in->blend;
    c->ctx.measured_valid = in->measured_valid;
    c->ctx.measured_delta_rad = in->measured_rad;
    (void)lat_cycle_run(&c->ctx, vehicle, table, traj, state, dt_s, out);
}

void app_core_take_sent(app_core_t *c, const lat_table_t *table, float sent_rad)
{
    lat_cycle_take_sent(&c->ctx, table, sent_rad);
}

#endif
