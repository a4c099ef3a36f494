/*
 * latq_target.h — the dare-actuator law's steady state (lat_target.h) in Q:
 *   δ_ss   = latq_feedforward with k3 = 0 at κ_ff, in Q28 rad
 *   e_φ_ss = −κ·(b + vx²·us_a), us_a = (m/(a+b))·(a/cr): vx² Q16, the bracket Q24 m, Q29 rad
 * κ_ff is the curvature of the first point at a path length ≥ vx·(D + τ) ahead of the matched
 * one. The path length comes from the points' s (latq_traj_init sums the chords once, in Q16),
 * so the walk compares integers and needs no square root; vx·(D + τ) is rounded to Q16 m.
 */
#ifndef LATQ_TARGET_H
#define LATQ_TARGET_H

#include "latq_types.h"

typedef struct {
    int32_t delta_ss_q28;   /**< rad */
    int32_t e_phi_ss_q29;   /**< rad */
    uint32_t preview_index; /**< the point δ_ss's curvature came from */
} latq_target_t;

/** The first point j ≥ from with s_j − s_from ≥ distance_q16 (m), or the last point;
 *  distance ≤ 0 gives `from`. Pure; cost: one compare per point walked. */
uint32_t latq_target_preview_index(const latq_traj_t *traj, uint32_t from, int32_t distance_q16);

/** The targets at vx (Q20) for the matched point `match` (< count), previewing by vx·latency
 *  (latency_q24 = actuator delay + lag, s). Pure apart from *sat; cost: the walk, ~8 multiplies. */
latq_target_t latq_target_compute(const latq_vehicle_t *veh, const latq_traj_t *traj,
                                  uint32_t match, int32_t vx_q20, int32_t latency_q24,
                                  uint32_t *sat);

#endif /* LATQ_TARGET_H */
