/*
 * latq_actuator.h — the command history and the road-wheel angle model (lat_actuator.h) in Q:
 *   δ[k+1] = φ·δ[k] + g0·u[k−m] + g1·u[k−m−1]
 * angles Q28 rad, φ, g0, g1 Q30 (converted once by latq_table_init); the three Q58 products
 * are summed in int64 and rounded once to Q28 (|δ|, |u| < 8 rad: no overflow).
 */
#ifndef LATQ_ACTUATOR_H
#define LATQ_ACTUATOR_H

#include "latq_types.h"

typedef struct {
    int32_t phi_q30;
    int32_t g0_q30;
    int32_t g1_q30;
    uint32_t m; /**< ≤ LAT_MAX_DELAY_STATES */
} latq_actuator_model_t;

/** δ[k+1] in Q28 from δ[k], this cycle's command u and the history (u[k−1] first). As the
 *  float module, the g1 term is left out when m = LAT_MAX_DELAY_STATES. Pure apart from *sat;
 *  cost: three 32×32→64 multiplies. */
int32_t latq_actuator_next_q28(const latq_actuator_model_t *model, int32_t delta_q28,
                               int32_t u_q28, const int32_t hist_q28[LAT_MAX_DELAY_STATES],
                               uint32_t *sat);

/** hist = [u, hist[0], …, hist[N−2]]. Cost O(N). */
void latq_actuator_push(int32_t hist_q28[LAT_MAX_DELAY_STATES], int32_t u_q28);

#endif /* LATQ_ACTUATOR_H */
