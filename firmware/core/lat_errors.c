/* lat_errors.c — lateral/heading errors at the matched point (see lat_errors.h). */
#include "lat_errors.h"

#include "lat_angle.h"
#include "lat_trig.h"

void lat_errors_compute(const lat_traj_point_t *ref, float x_m, float y_m, float phi_rad,
                        float vx_m_s, float vy_m_s, float yaw_rate_rad_s, lat_theta_ref_t mode,
                        lat_errors_t *out)
{
    const lat_sincos_t t = lat_sincos(ref->theta_rad);
    const float ct = t.cos, st = t.sin;
    const float dx = x_m - ref->x_m, dy = y_m - ref->y_m;
    const float kappa = ref->kappa_1_m;
    const float e_d = -st * dx + ct * dy;
    const float e_s = ct * dx + st * dy;
    const float theta_r = mode == LAT_THETA_REF_APOLLO ? ref->theta_rad : ref->theta_rad + kappa * e_s;
    /* φ − θ_r wrapped first: sin/cos of a small argument are more accurate than of φ near ±π
     * minus θ_r near ∓π */
    const float heading_err = lat_angle_wrap(phi_rad - theta_r);
    const lat_sincos_t h = lat_sincos(heading_err);
    const float ch = h.cos, sh = h.sin;

    float denom = 1.0f - kappa * e_d;
    out->flags = 0;
    if (denom < LAT_ERRORS_MIN_DENOM) {
        denom = LAT_ERRORS_MIN_DENOM;
        out->flags |= LAT_FLAG_CURV_GUARD;
    }
    const float s_dot = (vx_m_s * ch - vy_m_s * sh) / denom;

    out->e[LAT_E_D] = e_d;
    out->e[LAT_E_D_DOT] = vy_m_s * ch + vx_m_s * sh;
    out->e[LAT_E_PHI] = heading_err;
    out->e[LAT_E_PHI_DOT] = yaw_rate_rad_s - kappa * s_dot;
    out->e_s_m = e_s;
    out->theta_ref_rad = theta_r;
    out->k_r_1_m = kappa;
}
