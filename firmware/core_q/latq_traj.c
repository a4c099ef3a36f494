/* latq_traj.c — float32 trajectory points → Q points (see latq_traj.h). */
#include "latq_traj.h"

#include <string.h>

#include "latq_fixed.h"

static bool convert_point(const lat_traj_point_t *p, latq_traj_point_t *q)
{
    int64_t theta_q29;
    if (!latq_from_f32(p->theta_rad, LATQ_RAD_FRAC, &theta_q29)) {
        return false;
    }
    q->theta = latq_bam_from_rad_q29(theta_q29);
    return latq_from_f32_i32(p->x_m, LATQ_POS_FRAC, &q->x_q16) &&
           latq_from_f32_i32(p->y_m, LATQ_POS_FRAC, &q->y_q16) &&
           latq_from_f32_i32(p->kappa_1_m, LATQ_KAPPA_FRAC, &q->kappa_q28) &&
           q->x_q16 > -LATQ_POS_LIMIT && q->x_q16 < LATQ_POS_LIMIT &&
           q->y_q16 > -LATQ_POS_LIMIT && q->y_q16 < LATQ_POS_LIMIT;
}

latq_traj_status_t latq_traj_init(const lat_traj_t *in, latq_traj_point_t *buf, uint32_t cap,
                                  latq_traj_t *out, uint32_t *bad_index)
{
    memset(out, 0, sizeof *out);
    if (bad_index != NULL) {
        *bad_index = 0;
    }
    if (in == NULL || in->points == NULL || in->count < 2u) {
        return LATQ_TRAJ_ERR_EMPTY;
    }
    if (in->count > cap) {
        return LATQ_TRAJ_ERR_CAPACITY;
    }
    for (uint32_t i = 0; i < in->count; i++) {
        if (!convert_point(&in->points[i], &buf[i])) {
            if (bad_index != NULL) {
                *bad_index = i;
            }
            return LATQ_TRAJ_ERR_RANGE;
        }
    }
    *out = (latq_traj_t){ buf, in->count, in->origin_x_mm, in->origin_y_mm, in->id };
    return LATQ_TRAJ_OK;
}
