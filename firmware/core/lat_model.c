/* lat_model.c — A and B of the lateral error model (see lat_model.h). */
#include "lat_model.h"

#include <math.h>
#include <string.h>

bool lat_model_at(const lat_vehicle_t *veh, float vx_m_s, lat_model_t *out)
{
    (void)memset(out, 0, sizeof *out);
    if (!isfinite(vx_m_s) || !(vx_m_s > 0.0f)) {
        return false;
    }
    const float a = veh->a_m, b = veh->b_m, cf = veh->cf_n_rad, cr = veh->cr_n_rad;
    const float m = veh->m_kg, iz = veh->iz_kg_m2;
    const float c_sum = cf + cr;
    const float c_moment = a * cf - b * cr;
    const float c_inertia = a * a * cf + b * b * cr;

    out->a[0][1] = 1.0f;
    out->a[1][1] = c_sum / (m * vx_m_s);
    out->a[1][2] = -c_sum / m;
    out->a[1][3] = c_moment / (m * vx_m_s);
    out->a[2][3] = 1.0f;
    out->a[3][1] = c_moment / (iz * vx_m_s);
    out->a[3][2] = -c_moment / iz;
    out->a[3][3] = c_inertia / (iz * vx_m_s);
    out->b[1] = -cf / m;
    out->b[3] = -a * cf / iz;
    return true;
}
