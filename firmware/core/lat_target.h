/*
 * lat_target.h — the steady state the dare-actuator law regulates to: where the linear error
 * model rests on a circle of curvature κ driven at vx (lateral error zero), and the actuator
 * latency preview of the curvature that sets its steering.
 *
 * On a circle, φ̇ = vx·κ and (L = a + b; cf, cr < 0 by the project's convention)
 *   vy    = b·φ̇ + vx·(m·vx·φ̇·a/L)/cr
 *   δ_ss  = (vy + a·φ̇)/vx − (m·vx·φ̇·b/L)/cf = κ·[L − (m·vx²/L)·(b/cf − a/cr)]
 *   e_φ_ss = −vy/vx                          = −κ·[b + (m·vx²/L)·(a/cr)]
 * i.e. δ_ss is the lecture feedforward (lat_feedforward.h) with k3 = 0, and e_φ_ss the body
 * slip angle the car needs there. The right-hand forms (no division by vx) are the ones
 * computed, so vx = 0 is fine.
 *
 * The curvature of δ_ss is previewed: the command acts on the wheels only after the actuator's
 * delay plus its lag, during which the car drives about vx·(delay + lag) further, so δ_ss uses
 * κ_ff, the curvature at the point reached by walking the path forward that distance from the
 * matched point; e_φ_ss uses κ at the matched point itself.
 */
#ifndef LAT_TARGET_H
#define LAT_TARGET_H

#include "lat_types.h"

typedef struct {
    float delta_ss_rad;     /**< steady-state road-wheel angle for κ_ff */
    float e_phi_ss_rad;     /**< steady-state heading error for κ at the matched point */
    uint32_t preview_index; /**< the point κ_ff was taken from */
} lat_target_t;

/**
 * The point reached by walking `traj` forward from point `from` (< count) a path distance of
 * `distance_m` along the polyline's chords: the first point whose walked distance is
 * ≥ distance_m, or the last point if the path ends first. distance_m ≤ 0 or NaN gives `from`.
 * Pure; cost: one sqrtf and ~10 instructions per point walked, O(distance / point spacing),
 * ≤ count: the default EPS (0.13 s) at 30 m/s over 0.25 m points walks 16 of them (the whole
 * cycle then measures 2 560 instructions; bench 1). A latency of seconds over dense points
 * walks hundreds: that is the price of reading κ where the wheels will actually act.
 */
uint32_t lat_target_preview_index(const lat_traj_t *traj, uint32_t from, float distance_m);

/**
 * The steady-state targets at speed vx_m_s (any sign; only vx² enters) for the matched point
 * `match` (< traj->count), previewing δ_ss's curvature by vx·latency_s (latency_s = actuator
 * delay + lag, s). Uses a, b, cf, cr, m of `veh` (valid by lat_vehicle_valid). Non-finite
 * curvatures propagate. Pure; cost: lat_target_preview_index plus three divisions.
 */
lat_target_t lat_target_compute(const lat_vehicle_t *veh, const lat_traj_t *traj, uint32_t match,
                                float vx_m_s, float latency_s);

#endif /* LAT_TARGET_H */
