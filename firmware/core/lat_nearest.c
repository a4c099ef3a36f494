/* lat_nearest.c — windowed nearest-point search with a full-search fallback. */
#include "lat_nearest.h"

#include <math.h>

lat_nearest_t lat_nearest_in_range(const lat_traj_point_t *points, uint32_t first, uint32_t last,
                                   float x_m, float y_m)
{
    /* a point with a NaN coordinate never compares less, so it is never chosen (unless all
     * are, then `first`); window and full search agree on that too */
    lat_nearest_t best = { .index = first, .dist2_m2 = INFINITY, .full_search = false };
    for (uint32_t i = first; i <= last; i++) {
        const float dx = x_m - points[i].x_m;
        const float dy = y_m - points[i].y_m;
        const float d2 = dx * dx + dy * dy;
        /* strict: the first (lowest) index keeps a tie */
        if (d2 < best.dist2_m2) {
            best.index = i;
            best.dist2_m2 = d2;
        }
    }
    return best;
}

static lat_nearest_t full_search(const lat_traj_t *traj, float x_m, float y_m)
{
    lat_nearest_t best = lat_nearest_in_range(traj->points, 0, traj->count - 1u, x_m, y_m);
    best.full_search = true;
    return best;
}

lat_nearest_t lat_nearest_find(const lat_traj_t *traj, const lat_ctx_t *ctx, float x_m, float y_m)
{
    const uint32_t last_point = traj->count - 1u;
    if (!ctx->have_match || ctx->traj_id != traj->id || ctx->match_index > last_point) {
        return full_search(traj, x_m, y_m);
    }
    const uint32_t m = ctx->match_index;
    const uint32_t lo = m > LAT_NEAREST_HALF_WINDOW ? m - LAT_NEAREST_HALF_WINDOW : 0u;
    const uint32_t hi =
        last_point - m > LAT_NEAREST_HALF_WINDOW ? m + LAT_NEAREST_HALF_WINDOW : last_point;
    const lat_nearest_t w = lat_nearest_in_range(traj->points, lo, hi, x_m, y_m);
    /* A minimum on a window edge may continue outside the window. That includes an edge that
     * is the trajectory's end: past the end of a closed or looping path the true nearest point
     * can be the other end, which no window around the last match reaches. Only a window that
     * already spans the whole trajectory is trusted on its edges. */
    const bool whole = lo == 0u && hi == last_point;
    if (!whole && (w.index == lo || w.index == hi)) {
        return full_search(traj, x_m, y_m);
    }
    return w;
}
