/*
 * latq_errors.h — the error state at the matched point (the equations of lat_errors.h) in Q:
 *   e_d = −sin θ·dx + cos θ·dy (Q16),  e_s = cos θ·dx + sin θ·dy (Q16)
 *   θ_r = θ + κ·e_s (SEED) or θ (APOLLO), as binary angles; e_φ = φ − θ_r (wraps by itself)
 *   ė_d = vy·cos e_φ + vx·sin e_φ (Q20)
 *   ṡ   = (vx·cos e_φ − vy·sin e_φ) / max(1 − κ·e_d, LAT_ERRORS_MIN_DENOM): the numerator in Q50
 *         and the denominator in Q30, both int64, one int64 division → Q20 (truncated)
 *   ė_φ = φ̇ − κ·ṡ (Q24)
 * LAT_FLAG_CURV_GUARD as the float module. Saturations counted in *sat.
 */
#ifndef LATQ_ERRORS_H
#define LATQ_ERRORS_H

#include "latq_types.h"

/** The float module's guard LAT_ERRORS_MIN_DENOM (0.1f) in Q30, exactly: 0.1f is
 *  13421773·2^−27 (test_errors_q.c checks it against the float constant). */
#define LATQ_ERRORS_MIN_DENOM_Q30 107374184

typedef struct {
    int32_t e_d_q16;
    int32_t e_d_dot_q20;
    int32_t e_phi_q29;     /**< rad, [−π, π) */
    int32_t e_phi_dot_q24;
    int32_t e_s_q16;
    latq_bam_t theta_ref;
    int32_t k_r_q28;
    uint32_t flags;        /**< 0 or LAT_FLAG_CURV_GUARD */
} latq_errors_t;

/** Errors of the pose (x, y in Q16 m, φ) with body velocities vx, vy (Q20) and yaw rate (Q24)
 *  relative to `ref`. Pure apart from *sat; cost: two latq_sincos, one int64 division. */
void latq_errors_compute(const latq_traj_point_t *ref, int32_t x_q16, int32_t y_q16,
                         latq_bam_t phi, int32_t vx_q20, int32_t vy_q20, int32_t yaw_rate_q24,
                         lat_theta_ref_t mode, latq_errors_t *out, uint32_t *sat);

#endif /* LATQ_ERRORS_H */
