/* latq_actuator.c — command history and road-wheel angle model in Q (see latq_actuator.h). */
#include "latq_actuator.h"

#include "latq_fixed.h"

int32_t latq_actuator_next_q28(const latq_actuator_model_t *model, int32_t delta_q28,
                               int32_t u_q28, const int32_t hist_q28[LAT_MAX_DELAY_STATES],
                               uint32_t *sat)
{
    const uint32_t m = model->m;
    const int32_t u_m = m == 0u ? u_q28 : hist_q28[m - 1u];
    const int32_t u_m1 = m < (uint32_t)LAT_MAX_DELAY_STATES ? hist_q28[m] : 0;
    /* each product < 2^31·2^30; three of them < 2^63 */
    const int64_t sum = (int64_t)model->phi_q30 * delta_q28 + (int64_t)model->g0_q30 * u_m +
                        (int64_t)model->g1_q30 * u_m1;
    return latq_narrow(sum, LATQ_UNIT_FRAC, sat);
}

void latq_actuator_push(int32_t hist_q28[LAT_MAX_DELAY_STATES], int32_t u_q28)
{
    for (uint32_t i = (uint32_t)LAT_MAX_DELAY_STATES - 1u; i > 0u; i--) {
        hist_q28[i] = hist_q28[i - 1u];
    }
    hist_q28[0] = u_q28;
}
