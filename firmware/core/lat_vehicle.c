/* lat_vehicle.c — is a lat_vehicle_t usable (see lat_vehicle.h). */
#include "lat_vehicle.h"

#include <math.h>

static bool positive(float v) { return isfinite(v) && v > 0.0f; }

bool lat_vehicle_valid(const lat_vehicle_t *v)
{
    return positive(v->a_m) && positive(v->b_m) && positive(-v->cf_n_rad) &&
           positive(-v->cr_n_rad) && positive(v->m_kg) && positive(v->iz_kg_m2) &&
           positive(v->max_steer_rad) && positive(v->max_steer_rate_rad_s) &&
           isfinite(v->preview_time_s) && v->preview_time_s >= 0.0f &&
           isfinite(v->engage_speed_m_s) &&
           (v->theta_ref == LAT_THETA_REF_SEED || v->theta_ref == LAT_THETA_REF_APOLLO);
}
