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

/** Clear what persists between cycles (no match, last δ = 0). */
void lat_cycle_reset(lat_ctx_t *ctx);

/**
 * Run one cycle. dt_s is the time since the previous cycle (the rate limit allows
 * max_steer_rate·dt_s of change). Below engage speed, in reverse, or with a non-finite input
 * the output is held at ctx->last_delta_rad and the matching flag is set; the errors are still
 * computed when the inputs are finite so a monitor can see them.
 * Returns the result flags (also in out->flags).
 */
uint32_t lat_cycle_run(lat_ctx_t *ctx, const lat_vehicle_t *veh, const lat_table_t *table,
                       const lat_traj_t *traj, const lat_state_t *state, float dt_s,
                       lat_result_t *out);

#endif /* LAT_CYCLE_H */
