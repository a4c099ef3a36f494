/* lat_cycle.c — one control cycle: the modules composed in order (see lat_cycle.h). */
#include "lat_cycle.h"

#include <math.h>
#include <string.h>

#include "lat_actuator.h"
#include "lat_angle.h"
#include "lat_errors.h"
#include "lat_feedforward.h"
#include "lat_finite.h"
#include "lat_nearest.h"
#include "lat_output.h"
#include "lat_predict.h"
#include "lat_target.h"
#include "lat_vehicle.h"

/* Any of these keeps ctx->last_delta_rad as the output. */
#define HOLD_FLAGS (LAT_FLAG_BELOW_ENGAGE | LAT_FLAG_REVERSE | LAT_FLAG_BAD_INPUT)

void lat_cycle_reset(lat_ctx_t *ctx)
{
    (void)memset(ctx, 0, sizeof *ctx);
    ctx->blend = 1.0f;
}

void lat_cycle_hold(lat_ctx_t *ctx, float angle_rad)
{
    ctx->last_delta_rad = angle_rad;
    for (uint32_t i = 0; i < (uint32_t)LAT_MAX_DELAY_STATES; i++) {
        ctx->cmd_hist_rad[i] = angle_rad;
    }
    ctx->act_delta_rad = angle_rad;
    ctx->act_pred_rad = angle_rad;
}

static bool state_finite(const lat_state_t *s)
{
    return isfinite(s->phi_rad) && isfinite(s->vx_m_s) && isfinite(s->vy_m_s) &&
           isfinite(s->yaw_rate_rad_s);
}

static bool traj_usable(const lat_traj_t *t)
{
    return t != NULL && t->points != NULL && t->count >= 2u;
}

/* Map mm → local metres. The subtraction is exact in int64; the difference converts to float
 * exactly while it is below 2^24 mm (16.7 km from the origin) and the division by 1000 rounds
 * once, so a UTM-sized coordinate costs nothing beyond one float rounding of the local one. */
static float local_m(int32_t map_mm, int32_t origin_mm)
{
    const int64_t diff_mm = (int64_t)map_mm - (int64_t)origin_mm;
    return (float)diff_mm / 1000.0f;
}

void lat_cycle_take_sent(lat_ctx_t *ctx, const lat_table_t *table, float sent_rad)
{
    ctx->last_delta_rad = sent_rad;
    ctx->cmd_hist_rad[0] = sent_rad;
    if (table->params.method != LAT_METHOD_DARE_ACTUATOR) {
        ctx->act_pred_rad = sent_rad;
    } else if (table->act_m == 0u) {
        /* δ[k+1] = φ·δ̂ + g0·u[k] + g1·u[k−1], with the history as it was before the push
         * (only its first entry, u[k−1], is read at m = 0) */
        const lat_actuator_model_t model = { table->act_phi, table->act_g0, table->act_g1, 0u };
        float before[LAT_MAX_DELAY_STATES];
        for (uint32_t i = 0; i < (uint32_t)LAT_MAX_DELAY_STATES; i++) {
            before[i] = i + 1u < (uint32_t)LAT_MAX_DELAY_STATES ? ctx->cmd_hist_rad[i + 1u] : 0.0f;
        }
        ctx->act_pred_rad = lat_actuator_next_rad(&model, ctx->act_delta_rad, sent_rad, before);
    } else {
        /* act_m > 0: the prediction read only older commands, it stands */
    }
}

/* What the table and vehicle must give besides lat_vehicle_valid: the augmented law needs
 * its history length and delay within the ctx's arrays and a positive feedback clamp. */
static bool table_usable(const lat_table_t *t, const lat_vehicle_t *veh)
{
    if (t->n_rows == 0u) {
        return false;
    }
    if (t->params.method != LAT_METHOD_DARE_ACTUATOR) {
        return true;
    }
    return t->n_delay <= (uint32_t)LAT_MAX_DELAY_STATES &&
           t->n_gains == (uint32_t)LAT_X_HIST + t->n_delay &&
           t->act_m <= (uint32_t)LAT_MAX_DELAY_STATES && isfinite(veh->max_feedback_lat_error_m) &&
           veh->max_feedback_lat_error_m > 0.0f;
}

static float clamp_unit(float v)
{
    return v > 1.0f ? 1.0f : v < 0.0f ? 0.0f : v;
}

/* The dare-actuator law: steady state, augmented state, increment. Fills delta_ff (δ_ss),
 * preview_index and delta_unlimited (last output + Δu); returns Δu. The increment starts from
 * last_delta_rad, the angle actually commanded (= cmd_hist_rad[0] unless a caller restored only
 * last_delta_rad), so the rate limit holds whatever the history says. */
static float augmented_command(const lat_ctx_t *ctx, const lat_vehicle_t *veh,
                               const lat_table_t *table, const lat_traj_t *traj,
                               const lat_state_t *state, float delta_hat_rad, lat_result_t *out)
{
    const lat_target_t target =
        lat_target_compute(veh, traj, out->match_index, state->vx_m_s,
                           table->params.actuator_delay_s + table->params.actuator_lag_s);
    out->delta_ff_rad = target.delta_ss_rad;
    out->preview_index = target.preview_index;
    const lat_output_augmented_t x = {
        .e = out->e,
        .e_phi_ss_rad = target.e_phi_ss_rad,
        .e_d_max_m = veh->max_feedback_lat_error_m,
        .blend = clamp_unit(ctx->blend),
        .delta_hat_rad = delta_hat_rad,
        .delta_ss_rad = target.delta_ss_rad,
        .hist_rad = ctx->cmd_hist_rad,
        .n_delay = table->n_delay,
    };
    const float du = lat_output_increment(out->k, &x);
    out->delta_unlimited_rad = ctx->last_delta_rad + du;
    return du;
}

/* After the output u is known (the command, or the held angle): the estimate for the next
 * cycle, and u into the history. Without an actuator model (CARE/DARE) δ̂ follows u. */
static void actuator_update(lat_ctx_t *ctx, const lat_table_t *table, float delta_hat_rad,
                            float u_rad)
{
    if (table->params.method == LAT_METHOD_DARE_ACTUATOR) {
        const lat_actuator_model_t model = { table->act_phi, table->act_g0, table->act_g1,
                                             table->act_m };
        ctx->act_pred_rad = lat_actuator_next_rad(&model, delta_hat_rad, u_rad, ctx->cmd_hist_rad);
    } else {
        ctx->act_pred_rad = u_rad;
    }
    ctx->act_delta_rad = delta_hat_rad;
    lat_actuator_push(ctx->cmd_hist_rad, u_rad);
    ctx->last_delta_rad = u_rad;
}

uint32_t lat_cycle_run(lat_ctx_t *ctx, const lat_vehicle_t *veh, const lat_table_t *table,
                       const lat_traj_t *traj, const lat_state_t *state, float dt_s,
                       lat_result_t *out)
{
    if (out == NULL) {
        return LAT_FLAG_BAD_INPUT;
    }
    (void)memset(out, 0, sizeof *out);
    if (ctx == NULL) {
        out->flags = LAT_FLAG_BAD_INPUT;
        return out->flags;
    }
    out->delta_rad = ctx->last_delta_rad;
    out->match_index = ctx->match_index;
    out->act_pred_rad = ctx->act_pred_rad;
    out->act_delta_rad = ctx->act_pred_rad;
    if (veh == NULL || table == NULL || state == NULL || !lat_vehicle_valid(veh) ||
        !table_usable(table, veh) || !traj_usable(traj) || !state_finite(state)) {
        out->flags = LAT_FLAG_BAD_INPUT;
        return out->flags;
    }
    const bool augmented = table->params.method == LAT_METHOD_DARE_ACTUATOR;

    const lat_pose_t now = {
        .x_m = local_m(state->x_mm, traj->origin_x_mm),
        .y_m = local_m(state->y_mm, traj->origin_y_mm),
        .phi_rad = state->phi_rad,
    };
    const lat_pose_t pred = lat_predict_pose(now, state->vx_m_s, state->vy_m_s,
                                             state->yaw_rate_rad_s, veh->preview_time_s);
    out->pred_x_m = pred.x_m;
    out->pred_y_m = pred.y_m;
    out->pred_phi_rad = lat_angle_wrap(pred.phi_rad);

    uint32_t flags = 0;
    const lat_nearest_t near = lat_nearest_find(traj, ctx, pred.x_m, pred.y_m);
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

    lat_errors_t err;
    lat_errors_compute(&traj->points[near.index], pred.x_m, pred.y_m, pred.phi_rad,
                       state->vx_m_s, state->vy_m_s, state->yaw_rate_rad_s, veh->theta_ref, &err);
    flags |= err.flags;
    (void)memcpy(out->e, err.e, sizeof out->e);
    out->k_r_1_m = err.k_r_1_m;

    lat_table_gain_at(table, state->vx_m_s, out->k);
    out->n_gains = table->n_gains;

    /* δ̂ this cycle: the measured angle when the caller has a fresh one, else the model's */
    const bool measured_bad = ctx->measured_valid && !isfinite(ctx->measured_delta_rad);
    const float delta_hat = ctx->measured_valid && !measured_bad ? ctx->measured_delta_rad
                                                                 : ctx->act_pred_rad;
    out->act_delta_rad = delta_hat;

    float du = 0.0f;
    if (augmented) {
        du = augmented_command(ctx, veh, table, traj, state, delta_hat, out);
    } else {
        out->delta_ff_rad = lat_feedforward_rad(veh, state->vx_m_s, err.k_r_1_m, out->k);
        out->delta_unlimited_rad = lat_output_command(out->k, out->e, out->delta_ff_rad);
    }

    /* a trajectory point with NaN (the view is validated once, not per cycle) ends up here;
     * a NaN blend is named before the command it makes NaN */
    if (!lat_all_finite(out->e, LAT_N_STATES) || (augmented && isnan(ctx->blend)) ||
        !isfinite(out->delta_unlimited_rad) || !isfinite(dt_s) || !(dt_s > 0.0f) ||
        measured_bad) {
        flags |= LAT_FLAG_BAD_INPUT;
    }
    if (state->vx_m_s < 0.0f) {
        flags |= LAT_FLAG_REVERSE;
    } else if (state->vx_m_s < veh->engage_speed_m_s) {
        flags |= LAT_FLAG_BELOW_ENGAGE;
    } else {
        /* at or above the engage speed: no hold flag of its own */
    }
    if ((flags & HOLD_FLAGS) == 0u) {
        out->delta_rad =
            augmented
                ? lat_output_limit_increment(du, ctx->last_delta_rad, veh->max_steer_rad,
                                             veh->max_steer_rate_rad_s, dt_s, &flags)
                : lat_output_limit(out->delta_unlimited_rad, ctx->last_delta_rad,
                                   veh->max_steer_rad, veh->max_steer_rate_rad_s, dt_s, &flags);
    }
    actuator_update(ctx, table, delta_hat, out->delta_rad);
    out->flags = flags;
    return flags;
}
