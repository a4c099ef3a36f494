/*
 * latq_cycle.h — one whole control cycle in fixed point: the entry point of the Q core.
 *
 * The same pipeline, inputs, flags and hold rules as lat_cycle_run (lat_cycle.h), on the
 * converted vehicle (latq_vehicle_init), table (latq_table_init) and trajectory
 * (latq_traj_init). Integer arithmetic only (no float operation, no libm); no heap, no OS calls,
 * no globals; re-entrant for distinct contexts.
 */
#ifndef LATQ_CYCLE_H
#define LATQ_CYCLE_H

#include "latq_table.h"
#include "latq_types.h"

/** Clear what persists between cycles (no match, last δ, history and estimate 0, blend 1). */
void latq_cycle_reset(latq_ctx_t *ctx);

/** lat_cycle_hold in Q: the held angle (Q24 rad) becomes the last output, every command of the
 *  history and the estimate (Q28, clamped to ±8 rad). O(LAT_MAX_DELAY_STATES). */
void latq_cycle_hold(latq_ctx_t *ctx, int32_t angle_q24);

/**
 * Run one cycle; returns the flags (also in out->flags). As lat_cycle_run, with these
 * differences, all on inputs the float core would take:
 * - the state's float fields are converted exactly (latq_from_f32): φ (any finite value) to a
 *   binary angle, vx, vy to Q20 (|v| < 2048 m/s), φ̇ to Q24 (|φ̇| < 128 rad/s); a value outside
 *   its format, or a pose 16 384 m or more from the trajectory origin, is refused like a
 *   non-finite one (LAT_FLAG_BAD_INPUT, everything else zero, output held, ctx untouched);
 * - a vehicle or table whose conversion failed (latq_vehicle_init / latq_table_init left it
 *   zeroed) is refused like the float core's invalid vehicle or unopened table;
 * - dt_s outside (0, 128) s sets LAT_FLAG_BAD_INPUT and holds (the float core: not finite > 0);
 * - the trajectory was validated when converted, so a NaN point cannot reach the cycle;
 * - out->saturations counts the operations that saturated (latq_types.h; 0 on realistic input);
 * - the dare-actuator law runs on Q28 angles (history, δ̂, δ_ss, Δu; latq_types.h) and its
 *   increment starts from cmd_hist_q28[0], the last command at that precision (delta_q24 is it
 *   rounded); a held output keeps that command; blend and measured angle are the caller's Q
 *   values (no NaN exists there); a dare-actuator table with a vehicle whose feedback clamp is
 *   0 is refused like an unusable table; κ_ff's walk uses the points' Q16 path length s.
 * Cost: O(LAT_NEAREST_HALF_WINDOW) in steady state, O(count) after a new trajectory id or an
 * untrusted window; three latq_sincos, two int64 divisions (local frame), one for ṡ, one for
 * the table fraction.
 */
uint32_t latq_cycle_run(latq_ctx_t *ctx, const latq_vehicle_t *veh, const latq_table_t *table,
                        const latq_traj_t *traj, const lat_state_t *state, float dt_s,
                        latq_result_t *out);

#endif /* LATQ_CYCLE_H */
