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
 * delay plus its lag, during which the car drives about vx·(delay + lag) further, and the car's
 * lateral acceleration follows the wheels with a lag of its own (lat_target_response_lead_m),
 * so δ_ss uses κ_ff, the curvature at the point reached by walking the path forward
 * vx·(delay + lag) plus that lead from the matched point; e_φ_ss uses κ at the matched point.
 *
 * The car's lag: in the linear single-track model (the lecture's, stiffness magnitudes
 * Cf = −cf, Cr = −cr) the lateral acceleration answers the road-wheel angle as
 *   a_y/δ = Cf·(Iz·s² + b·Cr·L/vx·s + Cr·L) / (m·Iz·s² + d1·s + d0),
 *   d1 = (m·(a²Cf + b²Cr) + Iz·(Cf + Cr))/vx,   d0 = Cf·Cr·L²/vx² · (1 + K·vx²/L),
 * K = (m/L)·(b/Cf − a/Cr) the understeer gradient. Its low-frequency group delay (the slope of
 * the phase at ω → 0, how late a slowly varying a_y follows δ) is d1/d0 − b/vx, i.e. a
 * distance driven of
 *   lead = vx·(d1/d0 − b/vx) = A·vx²/(1 + K·vx²/L) − b,   A = (m·(a²Cf + b²Cr) + Iz·(Cf + Cr))/(Cf·Cr·L²)
 * (the sedan: 0 below 13.6 m/s, 2.0 m at 100 km/h; a heavy car with soft tyres and a large Iz:
 * over 20 m). A negative lead (the rear-axle term at low speed) is 0: the preview never looks
 * back. An oversteering car (K < 0) has a lead growing without bound toward its critical speed
 * sqrt(L/−K), where its steady state stops being one the car settles to: its lead is 0 once
 * 1 + K·vx²/L ≤ LAT_TARGET_LEAD_MIN_FRACTION (0.36: at and above 0.8× the critical speed, the
 * fraction at which the safety envelope also stops trusting that steady state), the curvature
 * preview then being the actuator's alone.
 */
#ifndef LAT_TARGET_H
#define LAT_TARGET_H

#include "lat_types.h"

/** 1 + K·vx²/L at or below which an oversteering car gets no lead (0.8² of its critical speed) */
#define LAT_TARGET_LEAD_MIN_FRACTION 0.36f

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
 * The car's own lead at speed vx_m_s (any sign; only vx² enters), m, ≥ 0 (header comment).
 * Uses a, b, cf, cr, m, iz of `veh` (valid by lat_vehicle_valid). Pure; cost: three divisions.
 */
float lat_target_response_lead_m(const lat_vehicle_t *veh, float vx_m_s);

/**
 * The steady-state targets at speed vx_m_s (any sign; only vx² enters) for the matched point
 * `match` (< traj->count), previewing δ_ss's curvature by vx·latency_s (latency_s = actuator
 * delay + lag, s) plus lat_target_response_lead_m. Uses a, b, cf, cr, m, iz of `veh` (valid by
 * lat_vehicle_valid). Non-finite curvatures propagate. Pure; cost: lat_target_preview_index
 * plus six divisions.
 */
lat_target_t lat_target_compute(const lat_vehicle_t *veh, const lat_traj_t *traj, uint32_t match,
                                float vx_m_s, float latency_s);

#endif /* LAT_TARGET_H */
