/* latq_output.c — the lecture law and the augmented increment law with their limits, in Q. */
#include "latq_output.h"

#include "latq_fixed.h"

#define ACC_FRAC (LATQ_GAIN_FRAC + LATQ_POS_FRAC) /* Q40: the finest product, k1·e_d */

static int64_t product_q40(int32_t k_q24, int32_t e, unsigned e_frac)
{
    const int64_t p = (int64_t)k_q24 * e;
    const unsigned gain_frac = LATQ_GAIN_FRAC, acc_frac = ACC_FRAC;
    const unsigned extra = gain_frac + e_frac - acc_frac;
    return extra == 0u ? p : latq_round_shift(p, extra);
}

int32_t latq_output_command_q24(const int32_t k_q24[LAT_N_STATES], const latq_errors_t *e,
                                int32_t delta_ff_q24, uint32_t *sat)
{
    int64_t feedback = product_q40(k_q24[LAT_E_D], e->e_d_q16, LATQ_POS_FRAC);
    feedback = latq_add64(feedback, product_q40(k_q24[LAT_E_D_DOT], e->e_d_dot_q20,
                                                LATQ_SPEED_FRAC), sat);
    feedback = latq_add64(feedback, product_q40(k_q24[LAT_E_PHI], e->e_phi_q29, LATQ_RAD_FRAC),
                          sat);
    feedback = latq_add64(feedback, product_q40(k_q24[LAT_E_PHI_DOT], e->e_phi_dot_q24,
                                                LATQ_RATE_FRAC), sat);
    const int64_t ff_q40 = (int64_t)delta_ff_q24 * 65536; /* · 2^(ACC_FRAC − LATQ_DELTA_FRAC) */
    return latq_narrow(latq_add64(ff_q40, -feedback, sat), ACC_FRAC - LATQ_DELTA_FRAC, sat);
}

int32_t latq_output_limit_q24(int32_t delta_q24, int32_t last_delta_q24, int32_t max_steer_q24,
                              int32_t max_steer_rate_q24, int32_t dt_q24, uint32_t *flags,
                              uint32_t *sat)
{
    int32_t delta = delta_q24;
    if (delta > max_steer_q24) {
        delta = max_steer_q24;
        *flags |= LAT_FLAG_ANGLE_LIMIT;
    } else if (delta < -max_steer_q24) {
        delta = -max_steer_q24;
        *flags |= LAT_FLAG_ANGLE_LIMIT;
    } else {
        /* within the angle limit */
    }
    const int32_t max_step = latq_mul(max_steer_rate_q24, dt_q24,
                                      LATQ_RATE_FRAC + LATQ_TIME_FRAC - LATQ_DELTA_FRAC, sat);
    const int32_t up = latq_add(last_delta_q24, max_step, sat);
    const int32_t down = latq_sub(last_delta_q24, max_step, sat);
    if (delta > up) {
        delta = up;
        *flags |= LAT_FLAG_RATE_LIMIT;
    } else if (delta < down) {
        delta = down;
        *flags |= LAT_FLAG_RATE_LIMIT;
    } else {
        /* within the rate limit */
    }
    return delta;
}

static int32_t clamp32(int32_t v, int32_t limit)
{
    return v > limit ? limit : v < -limit ? -limit : v;
}

int32_t latq_output_increment_q28(const int32_t *k_q24, const latq_output_augmented_t *in,
                                  uint32_t *sat)
{
    const int32_t a = in->blend_q30;
    const latq_errors_t *e = in->e;
    const int32_t e_d = latq_mul(clamp32(e->e_d_q16, in->e_d_max_q16), a, LATQ_UNIT_FRAC, sat);
    const int32_t e_d_dot = latq_mul(e->e_d_dot_q20, a, LATQ_UNIT_FRAC, sat);
    const int32_t e_phi =
        latq_mul(latq_sub(e->e_phi_q29, in->e_phi_ss_q29, sat), a, LATQ_UNIT_FRAC, sat);
    const int32_t e_phi_dot = latq_mul(e->e_phi_dot_q24, a, LATQ_UNIT_FRAC, sat);
    int64_t feedback = product_q40(k_q24[LAT_E_D], e_d, LATQ_POS_FRAC);
    feedback = latq_add64(feedback, product_q40(k_q24[LAT_E_D_DOT], e_d_dot, LATQ_SPEED_FRAC),
                          sat);
    feedback = latq_add64(feedback, product_q40(k_q24[LAT_E_PHI], e_phi, LATQ_RAD_FRAC), sat);
    feedback = latq_add64(feedback, product_q40(k_q24[LAT_E_PHI_DOT], e_phi_dot,
                                                LATQ_RATE_FRAC), sat);
    feedback = latq_add64(feedback,
                          product_q40(k_q24[LAT_X_DELTA],
                                      latq_sub(in->delta_hat_q28, in->delta_ss_q28, sat),
                                      LATQ_ANGLE_FRAC), sat);
    for (uint32_t i = 0; i < in->n_delay; i++) {
        feedback = latq_add64(feedback,
                              product_q40(k_q24[(uint32_t)LAT_X_HIST + i],
                                          latq_sub(in->hist_q28[i], in->delta_ss_q28, sat),
                                          LATQ_ANGLE_FRAC), sat);
    }
    return latq_narrow(-feedback, ACC_FRAC - LATQ_ANGLE_FRAC, sat);
}

int32_t latq_output_limit_increment_q28(int32_t du_q28, int32_t c0_q28, int32_t max_steer_q24,
                                        int32_t max_steer_rate_q24, int32_t dt_q24,
                                        uint32_t *flags, uint32_t *sat)
{
    const int32_t max_step = latq_mul(max_steer_rate_q24, dt_q24,
                                      LATQ_RATE_FRAC + LATQ_TIME_FRAC - LATQ_ANGLE_FRAC, sat);
    int32_t du = du_q28;
    if (du > max_step) {
        du = max_step;
        *flags |= LAT_FLAG_RATE_LIMIT;
    } else if (du < -max_step) {
        du = -max_step;
        *flags |= LAT_FLAG_RATE_LIMIT;
    } else {
        /* within the rate limit */
    }
    const int32_t max_steer_q28 = latq_sat32((int64_t)max_steer_q24 * 16, sat);
    const int32_t u = latq_add(c0_q28, du, sat);
    if (u > max_steer_q28 || u < -max_steer_q28) {
        *flags |= LAT_FLAG_ANGLE_LIMIT;
        return clamp32(u, max_steer_q28);
    }
    return u;
}
