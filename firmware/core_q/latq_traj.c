/* latq_traj.c — float32 trajectory points → Q points (see latq_traj.h). */
#include "latq_traj.h"

#include "latq_fixed.h"

/* inside ±LATQ_POS_LIMIT, so that the difference of two positions fits an int32 */
static bool inside_pos_limit(int32_t v_q16)
{
    return v_q16 > -LATQ_POS_LIMIT && v_q16 < LATQ_POS_LIMIT;
}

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
           inside_pos_limit(q->x_q16) && inside_pos_limit(q->y_q16);
}

/* round(√n) for any uint64 n, bit by bit (start-up only: no division, no float) */
static uint64_t isqrt_round(uint64_t n)
{
    uint64_t root = 0, rem = n, bit = (uint64_t)1 << 62;
    while (bit > rem) {
        bit >>= 2;
    }
    while (bit != 0u) {
        if (rem >= root + bit) {
            rem -= root + bit;
            root = (root >> 1) + bit;
        } else {
            root >>= 1;
        }
        bit >>= 2;
    }
    /* now root = ⌊√n⌋ and rem = n − root²; round up when n > root² + root ((root + ½)²) */
    return rem > root ? root + 1u : root;
}

/* the chord from a to b in Q16 m: both coordinates are inside ±2^30, so d² < 2^63 */
static uint64_t chord_q16(const latq_traj_point_t *a, const latq_traj_point_t *b)
{
    const int64_t dx = (int64_t)b->x_q16 - a->x_q16, dy = (int64_t)b->y_q16 - a->y_q16;
    const int64_t dx2 = dx * dx, dy2 = dy * dy;
    return isqrt_round((uint64_t)dx2 + (uint64_t)dy2);
}

latq_traj_status_t latq_traj_init(const lat_traj_t *in, latq_traj_point_t *buf, uint32_t cap,
                                  latq_traj_t *out, uint32_t *bad_index)
{
    *out = (latq_traj_t){ 0 };
    if (bad_index != NULL) {
        *bad_index = 0;
    }
    if (in == NULL || in->points == NULL || in->count < 2u) {
        return LATQ_TRAJ_ERR_EMPTY;
    }
    if (in->count > cap) {
        return LATQ_TRAJ_ERR_CAPACITY;
    }
    uint64_t s_q16 = 0;
    for (uint32_t i = 0; i < in->count; i++) {
        const bool ok = convert_point(&in->points[i], &buf[i]);
        if (ok && i > 0u) {
            s_q16 += chord_q16(&buf[i - 1u], &buf[i]);
        }
        buf[i].s_q16 = (uint32_t)s_q16;
        if (!ok || s_q16 > UINT32_MAX) {
            if (bad_index != NULL) {
                *bad_index = i;
            }
            return LATQ_TRAJ_ERR_RANGE;
        }
    }
    *out = (latq_traj_t){ buf, in->count, in->origin_x_mm, in->origin_y_mm, in->id };
    return LATQ_TRAJ_OK;
}
