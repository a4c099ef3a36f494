/* lat_output.c — state feedback plus feedforward, then angle and rate limits. */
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
    }
    const float max_step = max_steer_rate_rad_s * dt_s;
    if (delta > last_delta_rad + max_step) {
        delta = last_delta_rad + max_step;
        *flags |= LAT_FLAG_RATE_LIMIT;
    } else if (delta < last_delta_rad - max_step) {
        delta = last_delta_rad - max_step;
        *flags |= LAT_FLAG_RATE_LIMIT;
    }
    return delta;
}
