/* safety_envelope.c — the ISO 11270 envelope on the encoded steering command (see the header). */
#include "safety_envelope.h"

#include <math.h>

/* the raw bounds' cap: ±INT32_MAX / 4 keeps prev ± step inside int32 */
static const int32_t RAW_CAP = INT32_MAX / 4;

static bool finite_positive(float x)
{
    return isfinite(x) && x > 0.0f;
}

static bool finite_negative(float x)
{
    return isfinite(x) && x < 0.0f;
}

bool safety_limits_init(safety_limits_t *out, const safety_vehicle_t *v)
{
    *out = (safety_limits_t){ 0 };
    if (!finite_positive(v->a_m) || !finite_positive(v->b_m) ||
        !finite_negative(v->cf_n_rad) || !finite_negative(v->cr_n_rad) ||
        !finite_positive(v->m_kg) || !finite_positive(v->max_lat_accel_m_s2) ||
        !finite_positive(v->max_lat_jerk_m_s3) || !finite_positive(v->max_steer_rad) ||
        !finite_positive(v->max_steer_rate_rad_s) || !finite_positive(v->cycle_s) ||
        !finite_positive(v->angle_lsb_rad)) {
        return false;
    }
    const double l = (double)v->a_m + (double)v->b_m;
    const double k_us = (double)v->m_kg / l *
                        ((double)v->b_m / -(double)v->cf_n_rad - (double)v->a_m / -(double)v->cr_n_rad);
    *out = (safety_limits_t){
        .wheelbase_m = (float)l,
        .understeer_gradient_rad_m_s2 = (float)k_us,
        .max_lat_accel_m_s2 = v->max_lat_accel_m_s2,
        .max_lat_jerk_m_s3 = v->max_lat_jerk_m_s3,
        .max_steer_rad = v->max_steer_rad,
        .max_steer_rate_rad_s = v->max_steer_rate_rad_s,
        .cycle_s = v->cycle_s,
        .angle_lsb_rad = v->angle_lsb_rad,
    };
    return true;
}

/** (L + k·v²)/v² of the bicycle model with gradient k: +∞ standing, max(k, 0) for a
 * non-finite v (its limit as v → ∞, never negative). */
static float rad_per_lat_accel(const safety_limits_t *lim, float k, float vx_m_s)
{
    const float v = fabsf(vx_m_s);
    if (!isfinite(v)) {
        return k > 0.0f ? k : 0.0f;
    }
    if (!(v > 0.0f)) { /* standing: no lateral acceleration from any angle */
        return INFINITY;
    }
    const float v2 = v * v;
    return (lim->wheelbase_m + k * v2) / v2;
}

float safety_rad_per_lat_accel(const safety_limits_t *lim, float vx_m_s)
{
    /* an oversteering car's own gain grows without bound towards its critical speed: its
     * steps are bounded kinematically (see the header) */
    const float k = lim->understeer_gradient_rad_m_s2;
    return rad_per_lat_accel(lim, k > 0.0f ? k : 0.0f, vx_m_s);
}

bool safety_steady_state_bounds_angle(const safety_limits_t *lim, float vx_m_s)
{
    const float v = fabsf(vx_m_s);
    const float l = lim->wheelbase_m;
    return !isfinite(v) ||
           l + lim->understeer_gradient_rad_m_s2 * v * v > SAFETY_STEADY_STATE_MIN_FRACTION * l;
}

/** ⌊bound / lsb⌋' as a raw step count, never negative; +∞ saturates at INT32_MAX / 4. */
static int32_t raw_floor(float bound_rad, float lsb_rad)
{
    const float steps = floorf(bound_rad / lsb_rad + SAFETY_RAW_SLACK);
    const float cap = (float)RAW_CAP;
    if (!(steps > 0.0f)) {
        return 0;
    }
    return steps >= cap ? RAW_CAP : (int32_t)steps;
}

static int32_t clamp_i32(int32_t x, int32_t lo, int32_t hi)
{
    return x < lo ? lo : (x > hi ? hi : x);
}

/** +1, −1 or 0: the side a command must move to towards a larger |a_y| (0: none known). */
static int32_t lat_accel_side(float lat_accel_m_s2)
{
    if (!isfinite(lat_accel_m_s2)) {
        return 0;
    }
    return lat_accel_m_s2 > 0.0f ? 1 : (lat_accel_m_s2 < 0.0f ? -1 : 0);
}

int32_t safety_envelope_check_raw(const safety_limits_t *lim, float vx_m_s, float yaw_rate_rad_s,
                                  int32_t raw, int32_t prev_raw, bool *clamped)
{
    const float g = safety_rad_per_lat_accel(lim, vx_m_s);
    /* the angle: the car's own steady state, its gradient whatever its sign */
    const float g_angle = rad_per_lat_accel(lim, lim->understeer_gradient_rad_m_s2, vx_m_s);
    const bool steady = safety_steady_state_bounds_angle(lim, vx_m_s);
    const float angle_bound =
        steady ? fminf(lim->max_steer_rad, lim->max_lat_accel_m_s2 * g_angle) : lim->max_steer_rad;
    const int32_t a_raw = raw_floor(angle_bound, lim->angle_lsb_rad);
    const int32_t rate_raw =
        raw_floor(lim->max_steer_rate_rad_s * lim->cycle_s, lim->angle_lsb_rad) + 1;
    const int32_t jerk_raw =
        raw_floor(lim->max_lat_jerk_m_s3 * lim->cycle_s * g, lim->angle_lsb_rad);
    const int32_t s_raw = rate_raw < jerk_raw ? rate_raw : jerk_raw;
    const int32_t m_raw = raw_floor(lim->max_steer_rad, lim->angle_lsb_rad);
    const float lat_accel = vx_m_s * yaw_rate_rad_s;
    const int32_t side = lat_accel_side(lat_accel);
    const bool over = side != 0 && fabsf(lat_accel) > lim->max_lat_accel_m_s2;
    /* without a steady-state angle bound the measured a_y is the bound: over the limit, no step
     * may raise it */
    const int32_t raise_raw = (over && !steady) ? 0 : s_raw;
    /* a step that lowers the measured |a_y| causes none: bounded by the rate alone */
    const int32_t up_raw = side < 0 ? rate_raw : raise_raw;
    const int32_t down_raw = side > 0 ? rate_raw : raise_raw;
    const int32_t lo_raw = (over && side > 0) ? -m_raw : -a_raw;
    const int32_t hi_raw = (over && side < 0) ? m_raw : a_raw;
    /* the raw values are 16-bit CAN fields: the sums below cannot overflow int32 */
    const int32_t prev = clamp_i32(prev_raw, -RAW_CAP, RAW_CAP);
    int32_t out = clamp_i32(raw, prev - down_raw, prev + up_raw);
    out = clamp_i32(out, lo_raw, hi_raw);
    *clamped = out != raw;
    return out;
}
