/* latq_target.c — steady-state targets and the latency preview in Q (see latq_target.h). */
#include "latq_target.h"

#include "latq_feedforward.h"
#include "latq_fixed.h"

uint32_t latq_target_preview_index(const latq_traj_t *traj, uint32_t from, int32_t distance_q16)
{
    if (distance_q16 <= 0) {
        return from;
    }
    const uint32_t s0 = traj->points[from].s_q16;
    uint32_t j = from;
    /* s is non-decreasing, so s_j − s_from never wraps */
    while (j + 1u < traj->count && traj->points[j].s_q16 - s0 < (uint32_t)distance_q16) {
        j++;
    }
    return j;
}

int32_t latq_target_response_lead_q16(const latq_vehicle_t *veh, int32_t vx2_q16, uint32_t *sat)
{
    const int32_t yaw_stiffness_q24 = latq_add(
        LATQ_ONE_Q24,
        latq_mul(vx2_q16, veh->k_per_length_q34, LATQ_VX2_FRAC + LATQ_US_FRAC - LATQ_RATIO_FRAC,
                 sat),
        sat);
    if (yaw_stiffness_q24 <= LATQ_LEAD_MIN_Q24) {
        return 0; /* oversteering at or above 0.8× its critical speed */
    }
    const int32_t lag_m_q16 = latq_mul(vx2_q16, veh->lead_lag_q32,
                                       LATQ_VX2_FRAC + LATQ_LEAD_FRAC - LATQ_POS_FRAC, sat);
    /* lag / (1 + K·vx²/L): the Q16 numerator scaled by 2^24 over the Q24 divisor, both ≥ 0 */
    const int64_t scaled_q40 = (int64_t)lag_m_q16 * LATQ_ONE_Q24;
    const int32_t lead_q16 = latq_sub(
        latq_sat32(scaled_q40 / yaw_stiffness_q24, sat),
        latq_narrow(veh->b_q24, LATQ_LENGTH_FRAC - LATQ_POS_FRAC, sat), sat);
    return lead_q16 > 0 ? lead_q16 : 0;
}

latq_target_t latq_target_compute(const latq_vehicle_t *veh, const latq_traj_t *traj,
                                  uint32_t match, int32_t vx_q20, int32_t latency_q24,
                                  uint32_t *sat)
{
    const int32_t vx2_q16 = latq_mul(vx_q20, vx_q20, 2 * LATQ_SPEED_FRAC - LATQ_VX2_FRAC, sat);
    const int32_t distance_q16 = latq_add(
        latq_mul(vx_q20, latency_q24, LATQ_SPEED_FRAC + LATQ_TIME_FRAC - LATQ_POS_FRAC, sat),
        latq_target_response_lead_q16(veh, vx2_q16, sat), sat);
    const uint32_t ahead = latq_target_preview_index(traj, match, distance_q16);
    const int32_t slip_q24 = latq_add(
        veh->b_q24,
        latq_mul(vx2_q16, veh->us_a_cr_q34, LATQ_VX2_FRAC + LATQ_US_FRAC - LATQ_LENGTH_FRAC, sat),
        sat);
    const latq_target_t t = {
        .delta_ss_q28 = latq_feedforward(veh, vx_q20, traj->points[ahead].kappa_q28, 0,
                                         LATQ_ANGLE_FRAC, sat),
        .e_phi_ss_q29 = latq_sub(0, latq_mul(traj->points[match].kappa_q28, slip_q24,
                                             LATQ_KAPPA_FRAC + LATQ_LENGTH_FRAC - LATQ_RAD_FRAC,
                                             sat), sat),
        .preview_index = ahead,
    };
    return t;
}
