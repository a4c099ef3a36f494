/*
 * latq_feedforward.h — δ_f = k_r·[a + b − b·k3 − vx²·(us_b + us_a·(k3 − 1))] in Q (the float
 * formula of lat_feedforward.h with us_b = (m/(a+b))·(b/cf), us_a = (m/(a+b))·(a/cr) made once
 * by latq_vehicle_init). vx² is Q16 (saturates for |vx| ≥ 181 m/s), the bracket Q24 m, δ_f in
 * the caller's format: Q24 for the lecture law, Q28 (LATQ_ANGLE_FRAC) for the dare-actuator
 * law's δ_ss, which is this with k3 = 0 (lat_target.h).
 */
#ifndef LATQ_FEEDFORWARD_H
#define LATQ_FEEDFORWARD_H

#include "latq_types.h"

/** δ_f in rad, Q(out_frac) (≤ 28 + 24 − 1), for vx (Q20), k_r (Q28) and k3 = the gain on e_φ
 *  (Q24). Pure apart from *sat; cost: five 32×32→64 multiplies. */
int32_t latq_feedforward(const latq_vehicle_t *veh, int32_t vx_q20, int32_t k_r_q28,
                         int32_t k3_q24, unsigned out_frac, uint32_t *sat);

#endif /* LATQ_FEEDFORWARD_H */
