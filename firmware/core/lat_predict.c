/* lat_predict.c — constant-yaw-rate (arc) pose prediction (see lat_predict.h). */
#include "lat_predict.h"

#include <math.h>

#include "lat_trig.h"

/* sin(h)/h: the series below LAT_PREDICT_SERIES_H, where the quotient would cancel */
static float sinc(float h)
{
    if (fabsf(h) < LAT_PREDICT_SERIES_H) {
        const float h2 = h * h;
        return 1.0f - (h2 / 6.0f) * (1.0f - h2 / 20.0f);
    }
    return lat_sin(h) / h;
}

lat_pose_t lat_predict_pose(lat_pose_t pose, float vx_m_s, float vy_m_s, float yaw_rate_rad_s,
                            float t_s)
{
    if (!(t_s > 0.0f)) {
        return pose;
    }
    const float half = 0.5f * yaw_rate_rad_s * t_s;
    const float chord_s = t_s * sinc(half);
    const float mean_heading = pose.phi_rad + half;
    const lat_sincos_t m = lat_sincos(mean_heading);
    const float c = m.cos, s = m.sin;
    const lat_pose_t next = {
        .x_m = pose.x_m + chord_s * (vx_m_s * c - vy_m_s * s),
        .y_m = pose.y_m + chord_s * (vy_m_s * c + vx_m_s * s),
        .phi_rad = pose.phi_rad + yaw_rate_rad_s * t_s,
    };
    return next;
}
