/*
 * latq_nearest.h — the nearest trajectory point in integers, with the float search's window
 * rules (lat_nearest.h: LAT_NEAREST_HALF_WINDOW each side of the last match, trusted only when
 * the minimum is strictly inside the window or the window spans the whole trajectory, so a
 * minimum on the first or last point is re-checked by a full search; otherwise, and without a
 * usable last match, the full O(N) search; lowest index wins a tie).
 *
 * Squared distances are exact: Q16 differences squared in Q32, summed in a uint64 (positions
 * stay within ±LATQ_POS_LIMIT, latq_types.h, so nothing can overflow).
 */
#ifndef LATQ_NEAREST_H
#define LATQ_NEAREST_H

#include "latq_types.h"

typedef struct {
    uint32_t index;
    uint64_t dist2_q32; /**< squared distance, m², Q30 */
    bool full_search;
} latq_nearest_t;

/** Full search over points[first … last] (inclusive) for (x, y) in Q16 m, |x|, |y| <
 *  LATQ_POS_LIMIT. Cost O(last − first): two 32×32→64 multiplies per point. */
latq_nearest_t latq_nearest_in_range(const latq_traj_point_t *points, uint32_t first,
                                     uint32_t last, int32_t x_q16, int32_t y_q16);

/** As lat_nearest_find: windowed around ctx->match_index when it belongs to traj->id, else
 *  (or when the window is not trusted) full. `ctx` is only read. */
latq_nearest_t latq_nearest_find(const latq_traj_t *traj, const latq_ctx_t *ctx, int32_t x_q16,
                                 int32_t y_q16);

#endif /* LATQ_NEAREST_H */
