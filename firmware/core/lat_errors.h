/*
 * lat_errors.h — the error state e = [e_d, ė_d, e_φ, ė_φ] and the reference curvature at the
 * matched trajectory point (x_r, y_r, θ, κ). With c = (cos θ, sin θ), n = (−sin θ, cos θ) and
 * d = (x − x_r, y − y_r):
 *   e_d = nᵀd (positive = vehicle left of the path),  e_s = cᵀd (along the path)
 *   θ_r = θ + κ·e_s (LAT_THETA_REF_SEED, default) or θ (LAT_THETA_REF_APOLLO)
 *   ė_d = vy·cos(φ − θ_r) + vx·sin(φ − θ_r)
 *   e_φ = φ − θ_r wrapped to (−π, π]
 *   ṡ   = (vx·cos(φ − θ_r) − vy·sin(φ − θ_r)) / (1 − κ·e_d)
 *   ė_φ = φ̇ − κ·ṡ,  k_r = κ
 * Denominator guard: 1 − κ·e_d → 0 when the vehicle sits at the path's centre of curvature (and
 * is negative beyond it, where the projection onto the path is meaningless). When it is below
 * LAT_ERRORS_MIN_DENOM it is replaced by LAT_ERRORS_MIN_DENOM and LAT_FLAG_CURV_GUARD is set;
 * ṡ then stays bounded (|ṡ| ≤ 10·|v|) instead of changing sign or diverging.
 */
#ifndef LAT_ERRORS_H
#define LAT_ERRORS_H

#include "lat_types.h"

/** Smallest 1 − κ·e_d used for ṡ (dimensionless). */
#define LAT_ERRORS_MIN_DENOM 0.1f

typedef struct {
    float e[LAT_N_STATES]; /**< e_d (m), ė_d (m/s), e_φ (rad), ė_φ (rad/s) */
    float e_s_m;           /**< along-path offset from the matched point */
    float theta_ref_rad;   /**< θ_r actually used (not wrapped) */
    float k_r_1_m;         /**< κ of the matched point */
    uint32_t flags;        /**< 0 or LAT_FLAG_CURV_GUARD */
} lat_errors_t;

/**
 * Errors of the vehicle at local-frame pose (x_m, y_m, phi_rad) with body velocities vx, vy and
 * yaw rate, relative to trajectory point `ref`. Any φ is accepted (differences are wrapped).
 * Non-finite inputs give non-finite errors (the caller checks inputs first). Pure; cost: one
 * lat_sincos for θ and one for φ − θ_r (lat_trig.h), one division.
 */
void lat_errors_compute(const lat_traj_point_t *ref, float x_m, float y_m, float phi_rad,
                        float vx_m_s, float vy_m_s, float yaw_rate_rad_s, lat_theta_ref_t mode,
                        lat_errors_t *out);

#endif /* LAT_ERRORS_H */
