/*
 * latq_traj.h — a float32 trajectory (lat_types.h) converted once, when it is accepted, into
 * Q points: x, y in Q16 m, θ as a binary angle, κ in Q28 1/m, and s, the path length from the
 * first point, the sum of the chords (each √(dx² + dy²) of the Q16 points, rounded to Q16 by an
 * integer square root), for the dare-actuator law's latency preview (latq_target.h).
 */
#ifndef LATQ_TRAJ_H
#define LATQ_TRAJ_H

#include "latq_types.h"

typedef enum {
    LATQ_TRAJ_OK = 0,
    LATQ_TRAJ_ERR_EMPTY,     /**< NULL, no points, or count < 2 */
    LATQ_TRAJ_ERR_CAPACITY,  /**< more points than the caller's buffer */
    LATQ_TRAJ_ERR_RANGE,     /**< a value non-finite or outside its format (|x|, |y| ≥ 16 384 m,
                                  |θ| ≥ 2^34 rad, |κ| ≥ 8 1/m, a path
                                  longer than 65 536 m) */
} latq_traj_status_t;

/**
 * Convert `in` into `buf` (capacity `cap`, caller-owned, must outlive `out`) and point `out` at
 * it with the same origin and id. On error *out is all zero (points NULL, count 0) and
 * *bad_index (if not NULL) names the first point that failed. θ is taken modulo one turn
 * exactly. Integer-only; cost O(count).
 */
latq_traj_status_t latq_traj_init(const lat_traj_t *in, latq_traj_point_t *buf, uint32_t cap,
                                  latq_traj_t *out, uint32_t *bad_index);

#endif /* LATQ_TRAJ_H */
