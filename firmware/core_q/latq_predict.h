/*
 * latq_predict.h — the pose predicted t ahead on the arc of constant yaw rate (lat_predict.h's
 * closed form) in Q:
 *   h = φ̇·t/2 (rad Q29),  ℓ = t·sinc(h) (s Q24),  ψ = φ + h (binary angle)
 *   x' = x + ℓ·(vx·cos ψ − vy·sin ψ),  y' = y + ℓ·(vy·cos ψ + vx·sin ψ),  φ' = φ + φ̇·t
 * sinc(h) = sin(h)/h in Q30: the series 1 − (h²/6)·(1 − h²/20) for |h| < 0.05 rad (as the
 * float core; truncation < 4e-12), else latq_sincos(h) divided by h (int64 division; its
 * error ≤ 2e-9/|h| ≤ 4e-8 relative). Map velocities are rounded to Q20 m/s, the displacements
 * to Q16 m; φ̇·t goes to rad Q29 and then to a binary angle (exact modulo one turn).
 */
#ifndef LATQ_PREDICT_H
#define LATQ_PREDICT_H

#include "latq_types.h"

typedef struct {
    int32_t x_q16;
    int32_t y_q16;
    latq_bam_t phi;
} latq_pose_t;

/** The pose predicted t_q24 s ahead; t ≤ 0 returns `pose` unchanged. x', y' are kept inside
 *  ±LATQ_POS_LIMIT (16 384 m; counted in *sat when that acts). Pure apart from *sat; cost: one
 *  latq_sincos (two and a division when |h| ≥ 0.05 rad). */
latq_pose_t latq_predict_pose(latq_pose_t pose, int32_t vx_q20, int32_t vy_q20,
                              int32_t yaw_rate_q24, int32_t t_q24, uint32_t *sat);

#endif /* LATQ_PREDICT_H */
