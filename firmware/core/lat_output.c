/* lat_output.c — the lecture law and the augmented increment law, with their limits. */
#include "lat_output.h"

float lat_output_command(const float k[LAT_N_STATES], const float e[LAT_N_STATES],
                         float delta_ff_rad)
{
    float feedback = 0.0f;
    for (uint32_t i = 0; i < LAT_N_STATES; i++) {
        feedback += k[i] * e[i];
    }
    return delta_ff_rad - feedback;
}

float lat_output_limit(float delta_rad, float last_delta_rad, float max_steer_rad,
                       float max_steer_rate_rad_s, float dt_s, uint32_t *flags)
{
    float delta = delta_rad;
    if (delta > max_steer_rad) {
        delta = max_steer_rad;
        *flags |= LAT_FLAG_ANGLE_LIMIT;
    } else if (delta < -max_steer_rad) {
        delta = -max_steer_rad;
        *flags |= LAT_FLAG_ANGLE_LIMIT;
    } else {
        /* within ±max_steer */
    }
    const float max_step = max_steer_rate_rad_s * dt_s;
    if (delta > last_delta_rad + max_step) {
        delta = last_delta_rad + max_step;
        *flags |= LAT_FLAG_RATE_LIMIT;
    } else if (delta < last_delta_rad - max_step) {
        delta = last_delta_rad - max_step;
        *flags |= LAT_FLAG_RATE_LIMIT;
    } else {
        /* within one rate step of the last output */
    }
    return delta;
}

static float clamp(float v, float limit)
{
    return v > limit ? limit : v < -limit ? -limit : v;
}

float lat_output_increment(const float *k, const lat_output_augmented_t *in)
{
    const float a = in->blend;
    float feedback = k[LAT_E_D] * (clamp(in->e[LAT_E_D], in->e_d_max_m) * a) +
                     k[LAT_E_D_DOT] * (in->e[LAT_E_D_DOT] * a) +
                     k[LAT_E_PHI] * ((in->e[LAT_E_PHI] - in->e_phi_ss_rad) * a) +
                     k[LAT_E_PHI_DOT] * (in->e[LAT_E_PHI_DOT] * a) +
                     k[LAT_X_DELTA] * (in->delta_hat_rad - in->delta_ss_rad);
    for (uint32_t i = 0; i < in->n_delay; i++) {
        feedback += k[(uint32_t)LAT_X_HIST + i] * (in->hist_rad[i] - in->delta_ss_rad);
    }
    return -feedback;
}

float lat_output_limit_increment(float du_rad, float c0_rad, float max_steer_rad,
                                 float max_steer_rate_rad_s, float dt_s, uint32_t *flags)
{
    const float max_step = max_steer_rate_rad_s * dt_s;
    float du = du_rad;
    if (du > max_step) {
        du = max_step;
        *flags |= LAT_FLAG_RATE_LIMIT;
    } else if (du < -max_step) {
        du = -max_step;
        *flags |= LAT_FLAG_RATE_LIMIT;
    } else {
        /* within one rate step */
    }
    const float u = c0_rad + du;
    if (u > max_steer_rad || u < -max_steer_rad) {
        *flags |= LAT_FLAG_ANGLE_LIMIT;
        return clamp(u, max_steer_rad);
    }
    return u;
}
