/*
 * lat_cycle.h — one whole control cycle: the entry point of the core.
 *
 * predict(t_s) → local frame → nearest point → errors → K(vx) → feedforward → δ = −K·e + δ_f
 * → angle and rate limits. No heap, no OS calls, no globals; re-entrant for distinct contexts.
 */
#ifndef LAT_CYCLE_H
#define LAT_CYCLE_H

#include "lat_table.h"
#include "lat_types.h"

/** Clear what persists between cycles: no match, last δ, history and estimate 0, no measured
 *  angle, blend 1. O(1). */
void lat_cycle_reset(lat_ctx_t *ctx);

/**
 * While not steering: make `angle_rad` (the angle the wheel is held at, rad) the last output,
 * every command of the history and the actuator estimate and prediction, so the first active
 * cycle starts from it (bumpless: its rate limit and its augmented state begin there). The
 * match and the caller's fields (blend, measured angle) are kept. A non-finite angle is stored
 * as it is and holds the next cycle's output (LAT_FLAG_BAD_INPUT). O(LAT_MAX_DELAY_STATES).
 */
void lat_cycle_hold(lat_ctx_t *ctx, float angle_rad);

/**
 * Run one cycle. dt_s is the time since the previous cycle (the rate limit allows
 * max_steer_rate·dt_s of change). Below engage speed, in reverse, or with a non-finite input
 * the output is held at ctx->last_delta_rad and the matching flag is set; the errors are still
 * computed when the inputs are finite so a monitor can see them.
 * Returns the result flags (also in out->flags).
 *
 * Exactly:
 * - The pose is moved into the trajectory's local frame by int64 subtraction of the origin in
 *   mm, then converted to float metres (exact to 1 mm within 16.7 km of the origin), then
 *   predicted by veh->preview_time_s (lat_predict.h); search and errors use the predicted pose.
 * - LAT_FLAG_BAD_INPUT, everything else zero, output held, ctx untouched: a NULL pointer
 *   (a NULL `out` just returns the flag), a table that did not open (n_rows = 0), an invalid
 *   vehicle (a, b, m, iz, max_steer, max_steer_rate not finite > 0; cf, cr not finite < 0;
 *   preview_time not finite ≥ 0; engage_speed not finite; theta_ref not a known mode), a
 *   trajectory with points = NULL or count < 2, or a non-finite φ, vx, vy or φ̇.
 * - Otherwise the search, errors, K(vx), δ_f and delta_unlimited are always filled and ctx's
 *   match (index, traj id) is updated, and the output is held (ctx->last_delta_rad kept) when
 *   any of: LAT_FLAG_BAD_INPUT (dt_s not finite > 0, or a non-finite error or command, e.g. from
 *   a NaN trajectory point); LAT_FLAG_REVERSE (vx < 0; BELOW_ENGAGE is then not set);
 *   LAT_FLAG_BELOW_ENGAGE (0 ≤ vx < engage_speed).
 * - Not held: δ = lat_output_limit(delta_unlimited) (ANGLE_LIMIT / RATE_LIMIT flags) and
 *   ctx->last_delta_rad = δ. The rate limit starts from 0 after lat_cycle_reset.
 * - Informational flags, never holding: FULL_SEARCH (the nearest point came from the O(N)
 *   search), PATH_END (matched index 0 or count − 1), CURV_GUARD (lat_errors.h).
 * Cost: O(LAT_NEAREST_HALF_WINDOW) in steady state, O(count) after a new trajectory id or an
 * untrusted window; about ten sinf/cosf, a few divisions. Re-entrant for distinct ctx.
 */
uint32_t lat_cycle_run(lat_ctx_t *ctx, const lat_vehicle_t *veh, const lat_table_t *table,
                       const lat_traj_t *traj, const lat_state_t *state, float dt_s,
                       lat_result_t *out);

#endif /* LAT_CYCLE_H */
