/* lat_predict.c — constant-velocity pose prediction (see lat_predict.h). */
#include "lat_predict.h"

#include <math.h>

lat_pose_t lat_predict_pose(lat_pose_t pose, float vx_m_s, float vy_m_s, float yaw_rate_rad_s,
                            float t_s)
{
    if (!(t_s > 0.0f)) {
        return pose;
    }
    const float c = cosf(pose.phi_rad), s = sinf(pose.phi_rad);
    const lat_pose_t next = {
        .x_m = pose.x_m + vx_m_s * t_s * c - vy_m_s * t_s * s,
        .y_m = pose.y_m + vy_m_s * t_s * c + vx_m_s * t_s * s,
        .phi_rad = pose.phi_rad + yaw_rate_rad_s * t_s,
    };
    return next;
}
