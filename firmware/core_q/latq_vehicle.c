/* latq_vehicle.c — lat_vehicle_t → latq_vehicle_t (see latq_vehicle.h). */
#include "latq_vehicle.h"

#include <math.h>
#include "lat_vehicle.h"
#include "latq_fixed.h"

/* the feedback clamp is only needed by a dare-actuator table: a missing one (not finite > 0)
 * is stored as 0, which latq_cycle_run refuses with such a table; a value beyond Q16 does not
 * fit */
static bool fb_lat_error_q16(float e_max_m, int32_t *out)
{
    *out = 0;
    if (!isfinite(e_max_m) || !(e_max_m > 0.0f)) {
        return true;
    }
    return latq_from_f32_i32(e_max_m, LATQ_POS_FRAC, out) && *out > 0;
}

bool latq_vehicle_init(const lat_vehicle_t *veh, latq_vehicle_t *out)
{
    *out = (latq_vehicle_t){ 0 };
    if (veh == NULL || !lat_vehicle_valid(veh)) {
        return false;
    }
    const float wheelbase = veh->a_m + veh->b_m;
    const float mass_per_length = veh->m_kg / wheelbase;
    /* lat_target.h: A = −(m·(a²cf + b²cr) + Iz·(cf + cr))/(cf·cr·L²), K/L = (m/L²)(a/cr − b/cf) */
    const float lead_lag = -(veh->m_kg * (veh->a_m * veh->a_m * veh->cf_n_rad +
                                          veh->b_m * veh->b_m * veh->cr_n_rad) +
                             veh->iz_kg_m2 * (veh->cf_n_rad + veh->cr_n_rad)) /
                           (veh->cf_n_rad * veh->cr_n_rad * wheelbase * wheelbase);
    const float k_per_length =
        (mass_per_length / wheelbase) * (veh->a_m / veh->cr_n_rad - veh->b_m / veh->cf_n_rad);
    latq_vehicle_t q = { .theta_ref = veh->theta_ref };
    /* b before a + b: b < a + b, so in the other order b's own check could never fail */
    const bool fits =
        latq_from_f32_i32(veh->max_steer_rad, LATQ_DELTA_FRAC, &q.max_steer_q24) &&
        latq_from_f32_i32(veh->max_steer_rate_rad_s, LATQ_RATE_FRAC, &q.max_steer_rate_q24) &&
        latq_from_f32_i32(veh->preview_time_s, LATQ_TIME_FRAC, &q.preview_time_q24) &&
        latq_from_f32_i32(veh->engage_speed_m_s, LATQ_SPEED_FRAC, &q.engage_speed_q20) &&
        latq_from_f32_i32(veh->b_m, LATQ_LENGTH_FRAC, &q.b_q24) &&
        latq_from_f32_i32(wheelbase, LATQ_LENGTH_FRAC, &q.wheelbase_q24) &&
        latq_from_f32_i32(mass_per_length * (veh->b_m / veh->cf_n_rad), LATQ_US_FRAC,
                          &q.us_b_cf_q34) &&
        latq_from_f32_i32(mass_per_length * (veh->a_m / veh->cr_n_rad), LATQ_US_FRAC,
                          &q.us_a_cr_q34) &&
        latq_from_f32_i32(lead_lag, LATQ_LEAD_FRAC, &q.lead_lag_q32) &&
        latq_from_f32_i32(k_per_length, LATQ_US_FRAC, &q.k_per_length_q34) &&
        q.max_steer_q24 < 8 * LATQ_ONE_Q24 && /* |δ| < 8 rad: the Q28 command history */
        fb_lat_error_q16(veh->max_feedback_lat_error_m, &q.max_fb_lat_error_q16);
    if (!fits) {
        return false;
    }
    *out = q;
    return true;
}
