/* latq_feedforward.c — curvature feedforward in Q formats (see latq_feedforward.h). */
#include "latq_feedforward.h"

#include "latq_fixed.h"

int32_t latq_feedforward(const latq_vehicle_t *veh, int32_t vx_q20, int32_t k_r_q28,
                         int32_t k3_q24, unsigned out_frac, uint32_t *sat)
{
    const int32_t k3 = k3_q24;
    /* us_b + us_a·(k3 − 1): Q34·Q24 back by 24 */
    const int32_t g_q34 = latq_add(veh->us_b_cf_q34,
                                   latq_mul(veh->us_a_cr_q34, latq_sub(k3, LATQ_ONE_Q24, sat),
                                            LATQ_GAIN_FRAC, sat), sat);
    const int32_t vx2_q16 = latq_mul(vx_q20, vx_q20, 2 * LATQ_SPEED_FRAC - LATQ_VX2_FRAC, sat);
    const int32_t understeer_q24 =
        latq_mul(vx2_q16, g_q34, LATQ_VX2_FRAC + LATQ_US_FRAC - LATQ_LENGTH_FRAC, sat);
    const int32_t b_k3_q24 = latq_mul(veh->b_q24, k3, LATQ_GAIN_FRAC, sat);
    const int32_t bracket_q24 =
        latq_sub(latq_sub(veh->wheelbase_q24, b_k3_q24, sat), understeer_q24, sat);
    const unsigned kappa_length_frac = LATQ_KAPPA_FRAC + LATQ_LENGTH_FRAC;
    return latq_mul(k_r_q28, bracket_q24, kappa_length_frac - out_frac, sat);
}
