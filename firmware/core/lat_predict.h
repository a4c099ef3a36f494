/*
 * lat_predict.h — the prediction step: where the vehicle will be after the preview time t_s,
 * assuming constant body velocities and yaw rate over the horizon (first order):
 *   x' = x + vx·t_s·cos φ − vy·t_s·sin φ
 *   y' = y + vy·t_s·cos φ + vx·t_s·sin φ
 *   φ' = φ + φ̇·t_s          (velocities unchanged)
 * The errors are then computed at the predicted pose, which compensates actuator and
 * computation delay.
 */
#ifndef LAT_PREDICT_H
#define LAT_PREDICT_H

#include "lat_types.h"

/** A planar pose in the trajectory's local frame. */
typedef struct {
    float x_m;
    float y_m;
    float phi_rad; /**< not wrapped: callers wrap differences */
} lat_pose_t;

/**
 * The pose predicted `t_s` seconds ahead. t_s ≤ 0 (0 disables prediction) or NaN returns
 * `pose` unchanged, bit-exact. Non-finite velocities propagate as NaN. Pure; cost: one sinf,
 * one cosf.
 */
lat_pose_t lat_predict_pose(lat_pose_t pose, float vx_m_s, float vy_m_s, float yaw_rate_rad_s,
                            float t_s);

#endif /* LAT_PREDICT_H */
