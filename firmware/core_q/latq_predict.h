/*
 * latq_predict.h — the pose predicted t_s ahead (lat_predict.h's first-order model) in Q:
 *   x' = x + t·(vx·cos φ − vy·sin φ),  y' = y + t·(vy·cos φ + vx·sin φ),  φ' = φ + φ̇·t
 * Map velocities are rounded to Q20 m/s, the displacements to Q16 m; φ̇·t goes to rad Q29 and
 * then to a binary angle (exact modulo one turn).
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
 *  latq_sincos. */
latq_pose_t latq_predict_pose(latq_pose_t pose, int32_t vx_q20, int32_t vy_q20,
                              int32_t yaw_rate_q24, int32_t t_q24, uint32_t *sat);

#endif /* LATQ_PREDICT_H */
