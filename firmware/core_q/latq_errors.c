/* latq_errors.c — lateral and heading errors in Q formats (see latq_errors.h). */
#include "latq_errors.h"

#include "latq_fixed.h"
#include "latq_trig.h"

void latq_errors_compute(const latq_traj_point_t *ref, int32_t x_q16, int32_t y_q16,
                         latq_bam_t phi, int32_t vx_q20, int32_t vy_q20, int32_t yaw_rate_q24,
                         lat_theta_ref_t mode, latq_errors_t *out, uint32_t *sat)
{
    const latq_sincos_t t = latq_sincos(ref->theta);
    const int32_t dx = latq_sub(x_q16, ref->x_q16, sat);
    const int32_t dy = latq_sub(y_q16, ref->y_q16, sat);
    const int32_t kappa = ref->kappa_q28;
    const int32_t e_d = latq_dot2(-t.sin_q30, dx, t.cos_q30, dy, LATQ_UNIT_FRAC, sat);
    const int32_t e_s = latq_dot2(t.cos_q30, dx, t.sin_q30, dy, LATQ_UNIT_FRAC, sat);
    /* κ·e_s: Q28·Q16 = Q44 → rad Q29, kept in int64 (any size: it becomes an angle mod 2π) */
    const unsigned kappa_pos_to_rad = LATQ_KAPPA_FRAC + LATQ_POS_FRAC - LATQ_RAD_FRAC;
    const latq_bam_t theta_r =
        mode == LAT_THETA_REF_APOLLO
            ? ref->theta
            : ref->theta + latq_bam_from_rad_q29(
                               latq_round_shift((int64_t)kappa * e_s, kappa_pos_to_rad));
    const latq_bam_t heading_err = phi - theta_r;
    const latq_sincos_t h = latq_sincos(heading_err);

    /* 1 − κ·e_d in Q30, int64: large values (far outside a tight curve) are fine here */
    const unsigned kappa_pos_to_unit = LATQ_KAPPA_FRAC + LATQ_POS_FRAC - LATQ_UNIT_FRAC;
    int64_t denom = (int64_t)LATQ_ONE_Q30 -
                    latq_round_shift((int64_t)kappa * e_d, kappa_pos_to_unit);
    out->flags = 0;
    if (denom < LATQ_ERRORS_MIN_DENOM_Q30) {
        denom = LATQ_ERRORS_MIN_DENOM_Q30;
        out->flags |= LAT_FLAG_CURV_GUARD;
    }
    /* Q20·Q30 = Q50 each, |·| ≤ 2^61, so the difference fits; Q50 / Q30 = Q20 */
    const int64_t s_dot_num = (int64_t)vx_q20 * h.cos_q30 - (int64_t)vy_q20 * h.sin_q30;
    const int32_t s_dot = latq_sat32(s_dot_num / denom, sat);
    const unsigned kappa_speed_to_rate = LATQ_KAPPA_FRAC + LATQ_SPEED_FRAC - LATQ_RATE_FRAC;

    out->e_d_q16 = e_d;
    out->e_d_dot_q20 = latq_dot2(vy_q20, h.cos_q30, vx_q20, h.sin_q30, LATQ_UNIT_FRAC, sat);
    out->e_phi_q29 = latq_bam_to_rad_q29(heading_err);
    out->e_phi_dot_q24 =
        latq_sub(yaw_rate_q24, latq_mul(kappa, s_dot, kappa_speed_to_rate, sat), sat);
    out->e_s_q16 = e_s;
    out->theta_ref = theta_r;
    out->k_r_q28 = kappa;
}
