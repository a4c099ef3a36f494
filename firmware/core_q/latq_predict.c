/* latq_predict.c — constant-velocity pose prediction in Q formats (see latq_predict.h). */
#include "latq_predict.h"

#include "latq_fixed.h"
#include "latq_trig.h"

/* p + d kept strictly inside ±LATQ_POS_LIMIT (counted when the limit acts) */
static int32_t moved(int32_t p, int32_t d, uint32_t *sat)
{
    const int64_t v = (int64_t)p + d;
    if (v >= LATQ_POS_LIMIT || v <= -LATQ_POS_LIMIT) {
        (*sat)++;
        return v > 0 ? LATQ_POS_LIMIT - 1 : -(LATQ_POS_LIMIT - 1);
    }
    return (int32_t)v;
}

latq_pose_t latq_predict_pose(latq_pose_t pose, int32_t vx_q20, int32_t vy_q20,
                              int32_t yaw_rate_q24, int32_t t_q24, uint32_t *sat)
{
    if (t_q24 <= 0) {
        return pose;
    }
    const latq_sincos_t r = latq_sincos(pose.phi);
    /* map-frame velocity, Q20 (Q20·Q30 products, back by 30) */
    const int32_t vx_map = latq_dot2(vx_q20, r.cos_q30, vy_q20, -r.sin_q30, LATQ_UNIT_FRAC, sat);
    const int32_t vy_map = latq_dot2(vy_q20, r.cos_q30, vx_q20, r.sin_q30, LATQ_UNIT_FRAC, sat);
    const unsigned to_pos = LATQ_SPEED_FRAC + LATQ_TIME_FRAC - LATQ_POS_FRAC;
    const unsigned to_rad = LATQ_RATE_FRAC + LATQ_TIME_FRAC - LATQ_RAD_FRAC;
    const latq_pose_t next = {
        .x_q16 = moved(pose.x_q16, latq_mul(vx_map, t_q24, to_pos, sat), sat),
        .y_q16 = moved(pose.y_q16, latq_mul(vy_map, t_q24, to_pos, sat), sat),
        .phi = pose.phi + latq_bam_from_rad_q29(
                              latq_round_shift((int64_t)yaw_rate_q24 * t_q24, to_rad)),
    };
    return next;
}
