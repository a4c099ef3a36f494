/* lat_feedforward.c — curvature feedforward (see lat_feedforward.h). */
#include "lat_feedforward.h"

float lat_feedforward_rad(const lat_vehicle_t *veh, float vx_m_s, float k_r_1_m,
                          const float k[LAT_N_STATES])
{
    const float a = veh->a_m, b = veh->b_m;
    const float wheelbase = a + b;
    const float k3 = k[LAT_E_PHI];
    const float understeer = (veh->m_kg * vx_m_s * vx_m_s / wheelbase) *
                             (b / veh->cf_n_rad + (a / veh->cr_n_rad) * k3 - a / veh->cr_n_rad);
    return k_r_1_m * (wheelbase - b * k3 - understeer);
}
