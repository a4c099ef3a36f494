/* lat_cycle.c — one control cycle: the modules composed in order (see lat_cycle.h). */
#include "lat_cycle.h"

#include <math.h>
#include <string.h>

#include "lat_angle.h"
#include "lat_errors.h"
#include "lat_feedforward.h"
#include "lat_nearest.h"
#include "lat_output.h"
#include "lat_predict.h"
#include "lat_vehicle.h"

/* Any of these keeps ctx->last_delta_rad as the output. */
#define HOLD_FLAGS (LAT_FLAG_BELOW_ENGAGE | LAT_FLAG_REVERSE | LAT_FLAG_BAD_INPUT)

void lat_cycle_reset(lat_ctx_t *ctx)
{
    memset(ctx, 0, sizeof *ctx);
    ctx->blend = 1.0f;
}

void lat_cycle_hold(lat_ctx_t *ctx, float angle_rad)
{
    ctx->last_delta_rad = angle_rad;
    for (uint32_t i = 0; i < LAT_MAX_DELAY_STATES; i++) {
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

static bool all_finite(const float *v, size_t n)
{
    for (size_t i = 0; i < n; i++) {
        if (!isfinite(v[i])) {
            return false;
        }
    }
    return true;
}

uint32_t lat_cycle_run(lat_ctx_t *ctx, const lat_vehicle_t *veh, const lat_table_t *table,
                       const lat_traj_t *traj, const lat_state_t *state, float dt_s,
                       lat_result_t *out)
{
    if (out == NULL) {
        return LAT_FLAG_BAD_INPUT;
    }
    memset(out, 0, sizeof *out);
    if (ctx == NULL) {
        out->flags = LAT_FLAG_BAD_INPUT;
        return out->flags;
    }
    out->delta_rad = ctx->last_delta_rad;
    out->match_index = ctx->match_index;
    if (veh == NULL || table == NULL || state == NULL || table->n_rows == 0u ||
        !lat_vehicle_valid(veh) || !traj_usable(traj) || !state_finite(state)) {
        out->flags = LAT_FLAG_BAD_INPUT;
        return out->flags;
    }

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
    memcpy(out->e, err.e, sizeof out->e);
    out->k_r_1_m = err.k_r_1_m;

    lat_table_gain_at(table, state->vx_m_s, out->k);
    out->delta_ff_rad = lat_feedforward_rad(veh, state->vx_m_s, err.k_r_1_m, out->k);
    out->delta_unlimited_rad = lat_output_command(out->k, out->e, out->delta_ff_rad);

    /* a trajectory point with NaN (the view is validated once, not per cycle) ends up here */
    if (!all_finite(out->e, LAT_N_STATES) || !isfinite(out->delta_unlimited_rad) ||
        !isfinite(dt_s) || !(dt_s > 0.0f)) {
        flags |= LAT_FLAG_BAD_INPUT;
    }
    if (state->vx_m_s < 0.0f) {
        flags |= LAT_FLAG_REVERSE;
    } else if (state->vx_m_s < veh->engage_speed_m_s) {
        flags |= LAT_FLAG_BELOW_ENGAGE;
    }
    if ((flags & HOLD_FLAGS) == 0u) {
        out->delta_rad = lat_output_limit(out->delta_unlimited_rad, ctx->last_delta_rad,
                                          veh->max_steer_rad, veh->max_steer_rate_rad_s, dt_s,
                                          &flags);
        ctx->last_delta_rad = out->delta_rad;
    }
    out->flags = flags;
    return flags;
}
