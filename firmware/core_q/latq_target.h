/*
 * latq_target.h — the dare-actuator law's steady state (lat_target.h) in Q:
 *   δ_ss   = latq_feedforward with k3 = 0 at κ_ff, in Q28 rad
 *   e_φ_ss = −κ·(b + vx²·us_a), us_a = (m/(a+b))·(a/cr): vx² Q16, the bracket Q24 m, Q29 rad
 * κ_ff is the curvature of the first point at a path length ≥ vx·(D + τ) + lead ahead of the
 * matched one, lead the car's own (lat_target.h): A·vx²/(1 + K·vx²/L) − b, at least 0, and 0
 * once 1 + K·vx²/L ≤ 0.36 — in Q: K/L·vx² to Q24, A·vx² to Q16 m, one 64-bit division (exact
 * integer arithmetic, so the same bits on every target). The path length comes from the
 * points' s (latq_traj_init sums the chords once, in Q16), so the walk compares integers and
 * needs no square root; vx·(D + τ) is rounded to Q16 m.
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

/** LAT_TARGET_LEAD_MIN_FRACTION (0.36) in Q24, rounded */
#define LATQ_LEAD_MIN_Q24 6039798

/** The car's own lead (lat_target_response_lead_m) at vx² (Q16, ≥ 0), in Q16 m, ≥ 0. Pure apart
 *  from *sat; cost: two multiplies and one 64-bit division. */
int32_t latq_target_response_lead_q16(const latq_vehicle_t *veh, int32_t vx2_q16, uint32_t *sat);

/** The targets at vx (Q20) for the matched point `match` (< count), previewing by vx·latency
 *  (latency_q24 = actuator delay + lag, s) plus the car's lead. Pure apart from *sat; cost: the
 *  walk, ~10 multiplies, one 64-bit division. */
latq_target_t latq_target_compute(const latq_vehicle_t *veh, const latq_traj_t *traj,
                                  uint32_t match, int32_t vx_q20, int32_t latency_q24,
                                  uint32_t *sat);

#endif /* LATQ_TARGET_H */
