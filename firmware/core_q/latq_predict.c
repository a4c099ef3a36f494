/* latq_predict.c — constant-yaw-rate (arc) pose prediction in Q formats (see latq_predict.h). */
#include "latq_predict.h"

#include "latq_fixed.h"
#include "latq_trig.h"

/* 0.05 rad in Q29 (LAT_PREDICT_SERIES_H of the float core) */
#define SERIES_H_Q29 26843546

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

/* sin(h)/h in Q30 for h in rad Q29 (any int32: |h| < 4 rad, so the quotient is in (−0.2, 1]) */
static int32_t sinc_q30(int32_t h_q29)
{
    if (h_q29 < SERIES_H_Q29 && h_q29 > -SERIES_H_Q29) {
        const int64_t h2_q30 = latq_round_shift((int64_t)h_q29 * h_q29, 2 * LATQ_RAD_FRAC - 30);
        /* 1 − (h²/6)·(1 − h²/20); |h²| < 2^22 in Q30 here, so every product fits */
        const int64_t inner_q30 = (int64_t)LATQ_ONE_Q30 - h2_q30 / 20;
        const int64_t term_q30 = latq_round_shift((h2_q30 / 6) * inner_q30, 30);
        return (int32_t)((int64_t)LATQ_ONE_Q30 - term_q30);
    }
    const latq_sincos_t r = latq_sincos(latq_bam_from_rad_q29(h_q29));
    /* Q30 · 2^29 / Q29 = Q30; |sin h| ≤ |h| keeps it ≤ 2^30 */
    return (int32_t)(((int64_t)r.sin_q30 * LATQ_ONE_Q29) / h_q29);
}

latq_pose_t latq_predict_pose(latq_pose_t pose, int32_t vx_q20, int32_t vy_q20,
                              int32_t yaw_rate_q24, int32_t t_q24, uint32_t *sat)
{
    if (t_q24 <= 0) {
        return pose;
    }
    const unsigned to_rad = LATQ_RATE_FRAC + LATQ_TIME_FRAC - LATQ_RAD_FRAC;
    const int64_t turn_q29 = latq_round_shift((int64_t)yaw_rate_q24 * t_q24, to_rad);
    /* |φ̇·t| < 2^14 rad in int64; h beyond ±4 rad would not fit Q29, and such a horizon (more
     * than a full turn) predicts nothing useful: it saturates, counted */
    const int32_t half_q29 = latq_sat32(latq_round_shift(turn_q29, 1), sat);
    const int32_t chord_q24 = latq_mul(t_q24, sinc_q30(half_q29), 30, sat);
    const latq_sincos_t r = latq_sincos(pose.phi + latq_bam_from_rad_q29(half_q29));
    /* map-frame velocity along the mean heading, Q20 (Q20·Q30 products, back by 30) */
    const int32_t vx_map = latq_dot2(vx_q20, r.cos_q30, vy_q20, -r.sin_q30, LATQ_UNIT_FRAC, sat);
    const int32_t vy_map = latq_dot2(vy_q20, r.cos_q30, vx_q20, r.sin_q30, LATQ_UNIT_FRAC, sat);
    const unsigned to_pos = LATQ_SPEED_FRAC + LATQ_TIME_FRAC - LATQ_POS_FRAC;
    const latq_pose_t next = {
        .x_q16 = moved(pose.x_q16, latq_mul(vx_map, chord_q24, to_pos, sat), sat),
        .y_q16 = moved(pose.y_q16, latq_mul(vy_map, chord_q24, to_pos, sat), sat),
        .phi = pose.phi + latq_bam_from_rad_q29(turn_q29),
    };
    return next;
}
