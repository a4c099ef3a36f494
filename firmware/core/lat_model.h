/*
 * lat_model.h — the continuous-time 4-state lateral error model ė = A·e + B·δ at a speed vx.
 *
 * e = [e_d, ė_d, e_φ, ė_φ]; a, b: CoG to front/rear axle; cf, cr: axle cornering stiffness,
 * NEGATIVE by this project's convention (F = C·α); m mass; iz yaw inertia:
 *   A = | 0  1                      0                 0                       |
 *       | 0  (cf+cr)/(m·vx)        −(cf+cr)/m         (a·cf − b·cr)/(m·vx)    |
 *       | 0  0                      0                 1                       |
 *       | 0  (a·cf − b·cr)/(iz·vx) −(a·cf − b·cr)/iz  (a²·cf + b²·cr)/(iz·vx) |
 *   B = [0, −cf/m, 0, −a·cf/iz]ᵀ
 * (the lecture's transcription of A has two typos; these are the corrected forms). The cycle
 * does not use it — gains come from the offline table — but tools and tests do.
 */
#ifndef LAT_MODEL_H
#define LAT_MODEL_H

#include "lat_types.h"

typedef struct {
    float a[LAT_N_STATES][LAT_N_STATES]; /**< A, row-major, 1/s and 1/s² entries */
    float b[LAT_N_STATES];               /**< B, per rad of steering */
} lat_model_t;

/**
 * Fill `out` with A and B at speed vx_m_s. The model is singular at vx = 0 (terms ∝ 1/vx) and
 * is not mirrored for reverse: vx ≤ 0 or non-finite returns false and leaves `out` all zero.
 * Uses only a, b, cf, cr, m, iz of `veh`. Pure; cost: a handful of divisions.
 */
bool lat_model_at(const lat_vehicle_t *veh, float vx_m_s, lat_model_t *out);

#endif /* LAT_MODEL_H */
