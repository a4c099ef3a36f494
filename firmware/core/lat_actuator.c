/* lat_actuator.c — command history and road-wheel angle estimate (see lat_actuator.h). */
#include "lat_actuator.h"

float lat_actuator_next_rad(const lat_actuator_model_t *model, float delta_rad, float u_rad,
                            const float hist_rad[LAT_MAX_DELAY_STATES])
{
    const uint32_t m = model->m;
    const float u_m = m == 0u ? u_rad : hist_rad[m - 1u];
    const float u_m1 = m < (uint32_t)LAT_MAX_DELAY_STATES ? hist_rad[m] : 0.0f;
    return model->phi * delta_rad + model->g0 * u_m + model->g1 * u_m1;
}

void lat_actuator_push(float hist_rad[LAT_MAX_DELAY_STATES], float u_rad)
{
    for (uint32_t i = (uint32_t)LAT_MAX_DELAY_STATES - 1u; i > 0u; i--) {
        hist_rad[i] = hist_rad[i - 1u];
    }
    hist_rad[0] = u_rad;
}
