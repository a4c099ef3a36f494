/*
 * lat_feedforward.h — the steady-state steering for the reference curvature k_r:
 *   δ_f = k_r·[a + b − b·k3 − (m·vx²/(a+b))·(b/cf + (a/cr)·k3 − a/cr)]
 * with k3 = K(3) (1-based), the gain on e_φ, i.e. k[LAT_E_PHI] = k[2]; cf, cr negative
 * (F = C·α), so the vx² term is the understeer correction.
 */
#ifndef LAT_FEEDFORWARD_H
#define LAT_FEEDFORWARD_H

#include "lat_types.h"

/**
 * δ_f in rad (positive = left) for speed vx_m_s (any sign; only vx² enters), curvature
 * k_r_1_m and the gains `k` used this cycle. Uses a, b, cf, cr, m of `veh` (cf, cr ≠ 0,
 * a + b > 0). Pure; cost: three divisions.
 */
float lat_feedforward_rad(const lat_vehicle_t *veh, float vx_m_s, float k_r_1_m,
                          const float k[LAT_N_STATES]);

#endif /* LAT_FEEDFORWARD_H */
