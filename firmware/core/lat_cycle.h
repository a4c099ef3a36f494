/*
 * lat_cycle.h — one whole control cycle: the entry point of the core.
 *
 * local frame → predict(t_s) → nearest point → errors → K(vx) → then by the table's method
 * either the lecture's δ = −K·e + δ_f (CARE/DARE), or the actuator-aware increment
 * u = u[k−1] − K·x̃ on the augmented state (DARE-ACTUATOR) → limits → command history and
 * actuator estimate. No heap, no OS calls, no globals; re-entrant for distinct contexts.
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
 * After a lat_cycle_run whose output a later stage changed (a safety envelope sent less than
 * the core asked for): make `sent_rad` the last output and the newest command of the history,
 * and redo the actuator prediction where it read this cycle's command (a delay below one period,
 * act_m = 0; CARE/DARE tables: the prediction is the command itself). `table` is the one the
 * cycle ran with. So the next increment starts from what went on the bus and the estimate
 * follows it. O(1).
 */
void lat_cycle_take_sent(lat_ctx_t *ctx, const lat_table_t *table, float sent_rad);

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
 *   predicted by veh->preview_time_s on an arc (lat_predict.h); search and errors use the
 *   predicted pose.
 * - LAT_FLAG_BAD_INPUT, everything else zero (act_pred/act_delta = ctx->act_pred_rad), output
 *   held, ctx untouched: a NULL pointer (a NULL `out` just returns the flag), a table that did
 *   not open (n_rows = 0), an invalid vehicle (a, b, m, iz, max_steer, max_steer_rate not
 *   finite > 0; cf, cr not finite < 0; preview_time not finite ≥ 0; engage_speed not finite;
 *   theta_ref not a known mode; with a dare-actuator table also max_feedback_lat_error not
 *   finite > 0, or a table whose n_delay/n_gains/act_m exceed the ctx's arrays), a trajectory
 *   with points = NULL or count < 2, or a non-finite φ, vx, vy or φ̇.
 * - Otherwise the search, errors, K(vx) (out->n_gains of them), delta_ff, delta_unlimited and
 *   act_delta are always filled and ctx's match (index, traj id) is updated.
 *   CARE/DARE table (the lecture's law): δ_f = lat_feedforward_rad, delta_unlimited =
 *   −K·e + δ_f, limited by lat_output_limit (angle, then rate from the last output).
 *   DARE-ACTUATOR table: delta_ff = δ_ss and e_φ_ss of lat_target.h (κ_ff walked ahead by
 *   vx·(actuator_delay + actuator_lag), out->preview_index), Δu = lat_output_increment on
 *   x̃ (e_d clamped to ±max_feedback_lat_error, the error part weighted by clamp(blend, 0, 1)),
 *   delta_unlimited = last output + Δu, limited by lat_output_limit_increment (rate on Δu,
 *   then angle).
 * - δ̂ (out->act_delta_rad) is ctx->measured_delta_rad when ctx->measured_valid, else the
 *   model's prediction ctx->act_pred_rad (= out->act_pred_rad, made last cycle).
 * - The output is held (δ = ctx->last_delta_rad) when any of: LAT_FLAG_BAD_INPUT (dt_s not
 *   finite > 0, a non-finite error or command, e.g. from a NaN trajectory point, a non-finite
 *   measured angle while measured_valid, a NaN blend with a dare-actuator table);
 *   LAT_FLAG_REVERSE (vx < 0; BELOW_ENGAGE is then not set); LAT_FLAG_BELOW_ENGAGE
 *   (0 ≤ vx < engage_speed). Not held: the limited command (ANGLE_LIMIT / RATE_LIMIT flags).
 * - Then, held or not, the output δ is what was sent: ctx->last_delta_rad = δ, it is pushed
 *   into ctx->cmd_hist_rad, ctx->act_delta_rad = δ̂, and ctx->act_pred_rad = the actuator
 *   model's δ for the next cycle (lat_actuator.h, the table's coefficients; CARE/DARE tables
 *   carry no model: the prediction is δ itself). The rate limit starts from 0 after
 *   lat_cycle_reset, from the held angle after lat_cycle_hold.
 * - Informational flags, never holding: FULL_SEARCH (the nearest point came from the O(N)
 *   search), PATH_END (matched index 0 or count − 1), CURV_GUARD (lat_errors.h).
 * Cost: O(LAT_NEAREST_HALF_WINDOW) in steady state plus the points within the preview
 * distance, O(count) after a new trajectory id or an untrusted window; about ten lat_sincos, a
 * few divisions, 5 + n_delay multiply-adds and a history shift of LAT_MAX_DELAY_STATES.
 * Re-entrant for distinct ctx.
 */
uint32_t lat_cycle_run(lat_ctx_t *ctx, const lat_vehicle_t *veh, const lat_table_t *table,
                       const lat_traj_t *traj, const lat_state_t *state, float dt_s,
                       lat_result_t *out);

#endif /* LAT_CYCLE_H */
