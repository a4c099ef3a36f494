/*
 * lat_nearest.h — the trajectory point nearest to the vehicle, without O(N) every cycle.
 *
 * The windowed search looks at the points within LAT_NEAREST_HALF_WINDOW of the last match and
 * takes the minimum squared distance there. It trusts that answer only when the minimum lies
 * strictly inside the window (or the window spans the whole trajectory): along a path that
 * does not come back within a few metres of itself the distance to the vehicle falls towards
 * the true nearest point, so an interior window minimum is the global one and a minimum on the
 * edge means the vehicle has moved past the window. A minimum on the trajectory's first or last
 * point is not trusted either: past the end of a closed path (a lap) the nearest point may be
 * the other end. So while the nearest point is the first or the last one (the vehicle near or
 * beyond an end of the path, e.g. waiting at its start) each cycle costs a full search.
 * Everything else — no
 * previous match, a new trajectory id, a stale index, an untrusted window — is answered by the
 * full O(N) search. Both use the same distance arithmetic and the same tie rule (the lowest
 * index among equal squared distances), so a trusted windowed answer is exactly what the full
 * search returns. The whole window (not a descent) is scanned, so local minima caused by noisy
 * points within the window do not matter.
 */
#ifndef LAT_NEAREST_H
#define LAT_NEAREST_H

#include "lat_types.h"

/** Points searched each side of the last match: 2·32 + 1 distances per cycle in steady state. */
#define LAT_NEAREST_HALF_WINDOW 32u

typedef struct {
    uint32_t index;    /**< nearest point, 0 … count − 1 */
    float dist2_m2;    /**< its squared distance */
    bool full_search;  /**< the answer came from the O(N) search */
} lat_nearest_t;

/**
 * Full search over points[first … last] (inclusive, first ≤ last < the array's length) for the
 * point nearest to (x_m, y_m) in the local frame. Lowest index wins a tie; points whose
 * squared distance is NaN are skipped (if every one is, `first` with dist2 = +inf is returned).
 * Cost O(last − first).
 */
lat_nearest_t lat_nearest_in_range(const lat_traj_point_t *points, uint32_t first, uint32_t last,
                                   float x_m, float y_m);

/**
 * The point of `traj` (count ≥ 1) nearest to (x_m, y_m): windowed around ctx->match_index when
 * ctx->have_match and ctx->traj_id = traj->id and the index is in range, else (or when the
 * window's answer is untrusted, see above) a full search; `full_search` says which. `ctx` is
 * only read: the caller stores the answer (lat_cycle_run does). Cost O(window) when trusted,
 * else O(count).
 */
lat_nearest_t lat_nearest_find(const lat_traj_t *traj, const lat_ctx_t *ctx, float x_m, float y_m);

#endif /* LAT_NEAREST_H */
