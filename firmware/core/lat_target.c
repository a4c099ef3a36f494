/* lat_target.c — steady-state targets and the latency preview (see lat_target.h). */
#include "lat_target.h"

#include <math.h>

#include "lat_feedforward.h"

uint32_t lat_target_preview_index(const lat_traj_t *traj, uint32_t from, float distance_m)
{
    const lat_traj_point_t *p = traj->points;
    uint32_t j = from;
    float walked_m = 0.0f;
    while (j + 1u < traj->count && walked_m < distance_m) {
        const float dx = p[j + 1u].x_m - p[j].x_m, dy = p[j + 1u].y_m - p[j].y_m;
        walked_m += sqrtf(dx * dx + dy * dy);
        j++;
    }
    return j;
}

float lat_target_response_lead_m(const lat_vehicle_t *veh, float vx_m_s)
{
    const float a = veh->a_m, b = veh->b_m, cf = veh->cf_n_rad, cr = veh->cr_n_rad;
    const float wheelbase = a + b;
    const float vx2 = vx_m_s * vx_m_s;
    /* 1 + K·vx²/L with K = (m/L)·(a/cr − b/cf) in the signed convention */
    const float yaw_stiffness =
        1.0f + (veh->m_kg / (wheelbase * wheelbase)) * (a / cr - b / cf) * vx2;
    if (!(yaw_stiffness > LAT_TARGET_LEAD_MIN_FRACTION)) {
        return 0.0f; /* oversteering at or above 0.8× its critical speed */
    }
    /* cf, cr < 0: the numerator is negative, cf·cr positive */
    const float lag_s2_m = -(veh->m_kg * (a * a * cf + b * b * cr) + veh->iz_kg_m2 * (cf + cr)) /
                           (cf * cr * wheelbase * wheelbase);
    const float lead_m = lag_s2_m * vx2 / yaw_stiffness - b;
    return lead_m > 0.0f ? lead_m : 0.0f;
}

lat_target_t lat_target_compute(const lat_vehicle_t *veh, const lat_traj_t *traj, uint32_t match,
                                float vx_m_s, float latency_s)
{
    /* with k3 = 0 the lecture feedforward is exactly the circle's δ_ss */
    static const float NO_GAINS[LAT_N_STATES] = { 0.0f, 0.0f, 0.0f, 0.0f };
    const uint32_t ahead = lat_target_preview_index(
        traj, match, vx_m_s * latency_s + lat_target_response_lead_m(veh, vx_m_s));
    const float kappa = traj->points[match].kappa_1_m;
    const float mass_per_length = veh->m_kg / (veh->a_m + veh->b_m);
    const lat_target_t t = {
        .delta_ss_rad =
            lat_feedforward_rad(veh, vx_m_s, traj->points[ahead].kappa_1_m, NO_GAINS),
        .e_phi_ss_rad =
            -kappa * (veh->b_m + mass_per_length * vx_m_s * vx_m_s * (veh->a_m / veh->cr_n_rad)),
        .preview_index = ahead,
    };
    return t;
}
