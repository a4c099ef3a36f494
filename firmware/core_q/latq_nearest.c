/* latq_nearest.c — windowed nearest point with a full-search fallback, exact integer distances. */
#include "latq_nearest.h"

#include "lat_nearest.h"

/* both positions lie within ±LATQ_POS_LIMIT, so the difference fits an int32 and each square
 * a uint64 below 2^62: one 32×32→64 multiply per coordinate */
static uint64_t square(int32_t a, int32_t b)
{
    const int32_t d = a - b;
    const int64_t d2 = (int64_t)d * d;
    return (uint64_t)d2;
}

latq_nearest_t latq_nearest_in_range(const latq_traj_point_t *points, uint32_t first,
                                     uint32_t last, int32_t x_q16, int32_t y_q16)
{
    latq_nearest_t best = { .index = first, .dist2_q32 = UINT64_MAX, .full_search = false };
    for (uint32_t i = first; i <= last; i++) {
        const uint64_t d2 = square(x_q16, points[i].x_q16) + square(y_q16, points[i].y_q16);
        if (d2 < best.dist2_q32) { /* strict: the lowest index keeps a tie */
            best.index = i;
            best.dist2_q32 = d2;
        }
    }
    return best;
}

latq_nearest_t latq_nearest_find(const latq_traj_t *traj, const latq_ctx_t *ctx, int32_t x_q16,
                                 int32_t y_q16)
{
    const uint32_t end = traj->count - 1u;
    const uint32_t m = ctx->match_index;
    if (ctx->have_match && ctx->traj_id == traj->id && m <= end) {
        const uint32_t lo = m > LAT_NEAREST_HALF_WINDOW ? m - LAT_NEAREST_HALF_WINDOW : 0u;
        const uint32_t hi = end - m > LAT_NEAREST_HALF_WINDOW ? m + LAT_NEAREST_HALF_WINDOW : end;
        const latq_nearest_t w = latq_nearest_in_range(traj->points, lo, hi, x_q16, y_q16);
        /* an edge minimum is trusted only when the window is the whole trajectory (past a
         * path end the nearest point may be the other end: lat_nearest.h) */
        const bool whole = lo == 0u && hi == end;
        if (whole || (w.index != lo && w.index != hi)) {
            return w;
        }
    }
    latq_nearest_t full = latq_nearest_in_range(traj->points, 0, end, x_q16, y_q16);
    full.full_search = true;
    return full;
}
