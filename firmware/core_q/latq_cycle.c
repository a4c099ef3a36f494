/* latq_cycle.c — one control cycle in Q formats: the modules composed (see latq_cycle.h). */
#include "latq_cycle.h"

#include <string.h>

#include "latq_actuator.h"
#include "latq_errors.h"
#include "latq_feedforward.h"
#include "latq_fixed.h"
#include "latq_nearest.h"
#include "latq_output.h"
#include "latq_predict.h"
#include "latq_target.h"

#define HOLD_FLAGS (LAT_FLAG_BELOW_ENGAGE | LAT_FLAG_REVERSE | LAT_FLAG_BAD_INPUT)

void latq_cycle_reset(latq_ctx_t *ctx)
{
    *ctx = (latq_ctx_t){ .blend_q30 = LATQ_ONE_Q30 };
}

void latq_cycle_hold(latq_ctx_t *ctx, int32_t angle_q24)
{
    uint32_t sat = 0; /* an angle beyond ±8 rad is none the wheel can hold: clamped */
    const int32_t angle_q28 = latq_sat32((int64_t)angle_q24 * 16, &sat);
    ctx->last_delta_q24 = angle_q24;
    for (uint32_t i = 0; i < (uint32_t)LAT_MAX_DELAY_STATES; i++) {
        ctx->cmd_hist_q28[i] = angle_q28;
    }
    ctx->act_delta_q28 = angle_q28;
    ctx->act_pred_q28 = angle_q28;
}

/* map mm − origin mm → local metres Q16, ·2^16/1000 rounded half away from 0, in 32-bit
 * arithmetic: |d| = 1000·a + b gives a·2^16 + round(b·8192/125), exact; false (refused) at
 * LATQ_POS_LIMIT (16 384 m) or more */
static bool local_q16(int32_t map_mm, int32_t origin_mm, int32_t *out)
{
    const int64_t d = (int64_t)map_mm - origin_mm;
    const int64_t limit_mm = 16384000;
    if (d >= limit_mm || d <= -limit_mm) {
        return false;
    }
    const uint32_t mag = (uint32_t)(d < 0 ? -d : d);
    const uint32_t q = (mag / 1000u << LATQ_POS_FRAC) + ((mag % 1000u) * 8192u + 62u) / 125u;
    *out = d < 0 ? -(int32_t)q : (int32_t)q;
    return true;
}

typedef struct {
    latq_pose_t pose;
    int32_t vx_q20, vy_q20, yaw_rate_q24;
    bool reverse; /* vx < 0 as a float, even when it rounds to 0 in Q20 */
} q_state_t;

static bool state_to_q(const lat_state_t *s, const latq_traj_t *traj, q_state_t *q)
{
    int64_t phi_q29;
    if (!latq_from_f32(s->phi_rad, LATQ_RAD_FRAC, &phi_q29)) {
        return false;
    }
    q->pose.phi = latq_bam_from_rad_q29(phi_q29);
    uint32_t vx_bits;
    (void)memcpy(&vx_bits, &s->vx_m_s, sizeof vx_bits);
    q->reverse = (vx_bits >> 31) != 0u && (vx_bits & 0x7FFFFFFFu) != 0u; /* −0 is not < 0 */
    return latq_from_f32_i32(s->vx_m_s, LATQ_SPEED_FRAC, &q->vx_q20) &&
           latq_from_f32_i32(s->vy_m_s, LATQ_SPEED_FRAC, &q->vy_q20) &&
           latq_from_f32_i32(s->yaw_rate_rad_s, LATQ_RATE_FRAC, &q->yaw_rate_q24) &&
           local_q16(s->x_mm, traj->origin_x_mm, &q->pose.x_q16) &&
           local_q16(s->y_mm, traj->origin_y_mm, &q->pose.y_q16);
}

static void fill_errors(latq_result_t *out, const latq_errors_t *e)
{
    out->e_d_q16 = e->e_d_q16;
    out->e_d_dot_q20 = e->e_d_dot_q20;
    out->e_phi_q29 = e->e_phi_q29;
    out->e_phi_dot_q24 = e->e_phi_dot_q24;
    out->k_r_q28 = e->k_r_q28;
}

static bool q_table_usable(const latq_table_t *t, const latq_vehicle_t *veh)
{
    return t->n_rows != 0u &&
           (t->method != LAT_METHOD_DARE_ACTUATOR || veh->max_fb_lat_error_q16 > 0);
}

static int32_t clamp_unit_q30(int32_t v)
{
    return v > LATQ_ONE_Q30 ? LATQ_ONE_Q30 : v < 0 ? 0 : v;
}

/* The dare-actuator law (as the float core's augmented_command): fills delta_ff (δ_ss),
 * preview_index, delta_unlimited; returns Δu in Q28. */
static int32_t q_augmented_command(const latq_ctx_t *ctx, const latq_vehicle_t *veh,
                                 const latq_table_t *table, const latq_traj_t *traj,
                                 const latq_errors_t *err, int32_t vx_q20, int32_t delta_hat_q28,
                                 latq_result_t *out, uint32_t *sat)
{
    const latq_target_t target = latq_target_compute(veh, traj, out->match_index, vx_q20,
                                                     table->latency_q24, sat);
    out->delta_ff_q24 = latq_narrow(target.delta_ss_q28, LATQ_ANGLE_FRAC - LATQ_DELTA_FRAC, sat);
    out->preview_index = target.preview_index;
    const latq_output_augmented_t x = {
        .e = err,
        .e_phi_ss_q29 = target.e_phi_ss_q29,
        .e_d_max_q16 = veh->max_fb_lat_error_q16,
        .blend_q30 = clamp_unit_q30(ctx->blend_q30),
        .delta_hat_q28 = delta_hat_q28,
        .delta_ss_q28 = target.delta_ss_q28,
        .hist_q28 = ctx->cmd_hist_q28,
        .n_delay = table->n_delay,
    };
    const int32_t du = latq_output_increment_q28(out->k_q24, &x, sat);
    out->delta_unlimited_q24 = latq_narrow((int64_t)ctx->cmd_hist_q28[0] + du,
                                           LATQ_ANGLE_FRAC - LATQ_DELTA_FRAC, sat);
    return du;
}

/* History and estimate after the output u (Q28) is known; CARE/DARE: δ̂ follows u. */
static void q_actuator_update(latq_ctx_t *ctx, const latq_table_t *table, int32_t delta_hat_q28,
                            int32_t u_q28, uint32_t *sat)
{
    if (table->method == LAT_METHOD_DARE_ACTUATOR) {
        const latq_actuator_model_t model = { table->act_phi_q30, table->act_g0_q30,
                                              table->act_g1_q30, table->act_m };
        ctx->act_pred_q28 = latq_actuator_next_q28(&model, delta_hat_q28, u_q28,
                                                   ctx->cmd_hist_q28, sat);
    } else {
        ctx->act_pred_q28 = u_q28;
    }
    ctx->act_delta_q28 = delta_hat_q28;
    latq_actuator_push(ctx->cmd_hist_q28, u_q28);
}

uint32_t latq_cycle_run(latq_ctx_t *ctx, const latq_vehicle_t *veh, const latq_table_t *table,
                        const latq_traj_t *traj, const lat_state_t *state, float dt_s,
                        latq_result_t *out)
{
    if (out == NULL) {
        return LAT_FLAG_BAD_INPUT;
    }
    *out = (latq_result_t){ 0 };
    if (ctx == NULL) {
        out->flags = LAT_FLAG_BAD_INPUT;
        return out->flags;
    }
    out->delta_q24 = ctx->last_delta_q24;
    out->match_index = ctx->match_index;
    out->act_pred_q28 = ctx->act_pred_q28;
    out->act_delta_q28 = ctx->act_pred_q28;
    q_state_t s;
    if (veh == NULL || table == NULL || state == NULL || traj == NULL ||
        !q_table_usable(table, veh) || veh->max_steer_q24 <= 0 || traj->points == NULL ||
        traj->count < 2u || !state_to_q(state, traj, &s)) {
        out->flags = LAT_FLAG_BAD_INPUT;
        return out->flags;
    }
    const bool augmented = table->method == LAT_METHOD_DARE_ACTUATOR;
    uint32_t sat = 0;
    const latq_pose_t pred = latq_predict_pose(s.pose, s.vx_q20, s.vy_q20, s.yaw_rate_q24,
                                               veh->preview_time_q24, &sat);
    out->pred_x_q16 = pred.x_q16;
    out->pred_y_q16 = pred.y_q16;
    out->pred_phi = pred.phi;

    uint32_t flags = 0;
    const latq_nearest_t near = latq_nearest_find(traj, ctx, pred.x_q16, pred.y_q16);
    ctx->match_index = near.index;
    ctx->traj_id = traj->id;
    ctx->have_match = true;
    out->match_index = near.index;
    out->preview_index = near.index;
    if (near.full_search) {
        flags |= LAT_FLAG_FULL_SEARCH;
    }
    if (near.index == 0u || near.index == traj->count - 1u) {
        flags |= LAT_FLAG_PATH_END;
    }

    latq_errors_t err;
    latq_errors_compute(&traj->points[near.index], pred.x_q16, pred.y_q16, pred.phi, s.vx_q20,
                        s.vy_q20, s.yaw_rate_q24, veh->theta_ref, &err, &sat);
    flags |= err.flags;
    fill_errors(out, &err);

    latq_table_gain_at(table, s.vx_q20, out->k_q24);
    out->n_gains = table->n_gains;
    const int32_t delta_hat = ctx->measured_valid ? ctx->measured_delta_q28 : ctx->act_pred_q28;
    out->act_delta_q28 = delta_hat;

    int32_t du_q28 = 0;
    if (augmented) {
        du_q28 = q_augmented_command(ctx, veh, table, traj, &err, s.vx_q20, delta_hat, out, &sat);
    } else {
        out->delta_ff_q24 = latq_feedforward(veh, s.vx_q20, err.k_r_q28, out->k_q24[LAT_E_PHI],
                                             LATQ_DELTA_FRAC, &sat);
        out->delta_unlimited_q24 =
            latq_output_command_q24(out->k_q24, &err, out->delta_ff_q24, &sat);
    }

    int32_t dt_q24;
    if (!latq_from_f32_i32(dt_s, LATQ_TIME_FRAC, &dt_q24) || dt_q24 <= 0) {
        flags |= LAT_FLAG_BAD_INPUT;
    }
    if (s.reverse) {
        flags |= LAT_FLAG_REVERSE;
    } else if (s.vx_q20 < veh->engage_speed_q20) {
        flags |= LAT_FLAG_BELOW_ENGAGE;
    } else {
        /* forward at engage speed or above: not held for the speed */
    }
    /* the output u in Q28 for the history: the law's own, or δ (Q24) widened */
    int32_t u_q28 = latq_sat32((int64_t)ctx->last_delta_q24 * 16, &sat);
    if ((flags & HOLD_FLAGS) == 0u) {
        if (augmented) {
            u_q28 = latq_output_limit_increment_q28(du_q28, ctx->cmd_hist_q28[0],
                                                    veh->max_steer_q24, veh->max_steer_rate_q24,
                                                    dt_q24, &flags, &sat);
            out->delta_q24 = latq_narrow(u_q28, LATQ_ANGLE_FRAC - LATQ_DELTA_FRAC, &sat);
        } else {
            out->delta_q24 = latq_output_limit_q24(out->delta_unlimited_q24,
                                                   ctx->last_delta_q24, veh->max_steer_q24,
                                                   veh->max_steer_rate_q24, dt_q24, &flags,
                                                   &sat);
            u_q28 = latq_sat32((int64_t)out->delta_q24 * 16, &sat);
        }
    } else if (augmented) {
        u_q28 = ctx->cmd_hist_q28[0]; /* held: the command stays what it was, to Q28 */
    } else {
        /* held, lecture law: u is the held δ widened (above) */
    }
    ctx->last_delta_q24 = out->delta_q24;
    q_actuator_update(ctx, table, delta_hat, u_q28, &sat);
    out->flags = flags;
    out->saturations = sat;
    return flags;
}
