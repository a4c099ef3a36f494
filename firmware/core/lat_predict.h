/*
 * lat_predict.h — the prediction step: where the vehicle will be after the preview time t,
 * assuming its body velocities (vx, vy) and its yaw rate φ̇ stay constant over the horizon. The
 * vehicle then moves on a circular arc (a straight line when φ̇ = 0), in closed form:
 *   h  = φ̇·t/2                      (half the heading change)
 *   ℓ  = t·sin(h)/h                 (chord per unit speed; t·(1 − h²/6 + h⁴/120) for |h| < 0.05)
 *   x' = x + ℓ·(vx·cos(φ + h) − vy·sin(φ + h))
 *   y' = y + ℓ·(vy·cos(φ + h) + vx·sin(φ + h))
 *   φ' = φ + φ̇·t                    (velocities unchanged)
 * (the integral of the rotating body velocity: the chord of the arc points along the mean
 * heading φ + h). A car driving a circle is predicted onto the same circle, so prediction adds
 * no steady offset on a curve (the first-order straight-line step cut the chord inwards). The
 * series is used where sin(h)/h would lose digits; its truncation error (h⁶/5040 < 4e-12) is far
 * below float32 resolution. The errors are then computed at the predicted pose, which
 * compensates actuator and computation delay.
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

/** Below this |h| (rad) the chord factor sin(h)/h comes from its series. */
#define LAT_PREDICT_SERIES_H 0.05f

/**
 * The pose predicted `t_s` seconds ahead on the arc above. t_s ≤ 0 (0 disables prediction) or
 * NaN returns `pose` unchanged, bit-exact. Non-finite velocities propagate as NaN. Pure; cost:
 * one lat_sincos and one lat_sin (none for the series), one division.
 */
lat_pose_t lat_predict_pose(lat_pose_t pose, float vx_m_s, float vy_m_s, float yaw_rate_rad_s,
                            float t_s);

#endif /* LAT_PREDICT_H */
