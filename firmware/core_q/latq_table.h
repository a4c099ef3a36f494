/*
 * latq_table.h — the gain table in Q formats: converted once from a validated float32 table
 * (lat_table.h), then K(vx) looked up in integers with the float lookup's exact rules.
 *
 * Each float32 gain becomes round(k·2^24) (Q24, ±128); speeds become Q20 m/s. The lookup finds
 * the segment (the upper one at a shared boundary speed), the cell index u = ⌊(v − v0)/dv⌋ and
 * the fraction in Q30 by integer division (exact floor), and interpolates each gain as
 * lo + frac·(hi − lo) rounded: the result differs from the float64 interpolation of the Q24 rows
 * by at most 1 lsb (6e-8), and from the float32 rows by that plus 0.5 lsb of the conversion.
 * The rows are stored flat, n_gains (≤ LAT_MAX_GAINS) gains per row in the table's order, so a
 * 4-gain table needs no more RAM than before and an augmented one only what it uses. A dare-actuator table's
 * actuator model comes along: φ, g0, g1 in Q30, m as is, and delay + lag in Q24 s.
 */
#ifndef LATQ_TABLE_H
#define LATQ_TABLE_H

#include "lat_table.h"
#include "latq_types.h"

typedef struct {
    int32_t v0_q20;    /**< first grid speed, m/s */
    int32_t dv_q20;    /**< grid step, m/s, > 0 */
    uint32_t n_points; /**< ≥ 2 */
    uint32_t first_row;
} latq_table_segment_t;

/** A converted table; `gains_q24` points into the caller's storage. */
typedef struct {
    const int32_t *gains_q24; /**< n_rows × n_gains, row-major */
    uint32_t n_rows; /**< 0: not initialised (latq_cycle_run refuses it) */
    uint32_t n_gains;
    uint32_t n_delay;
    lat_method_t method;
    int32_t act_phi_q30, act_g0_q30, act_g1_q30;
    uint32_t act_m;
    int32_t latency_q24; /**< actuator delay + lag, s */
    uint32_t n_segments;
    latq_table_segment_t segments[LAT_TABLE_MAX_SEGMENTS];
    int32_t v_min_q20, v_max_q20;
} latq_table_t;

/**
 * Convert the opened table `t` (lat_table_open succeeded) into `out`, writing its gains into
 * `gains_q24` (capacity `cap_gains` int32 values, caller-owned, must outlive `out`; a table
 * needs n_rows·n_gains). Returns false, leaving *out all zero, when `t` is not open, needs more
 * than cap_gains values, or a gain or speed does
 * not fit (|k| ≥ 128, |v| ≥ 2048 m/s, a grid step below 1 lsb), or a dare-actuator table's
 * n_delay, n_gains or act_m exceed the ctx's arrays. Integer-only; cost O(n_rows·n_gains).
 */
bool latq_table_init(const lat_table_t *t, int32_t *gains_q24, uint32_t cap_gains,
                     latq_table_t *out);

/**
 * K at speed vx (Q20 m/s) in Q24, clamped to [v_min, v_max] like lat_table_gain_at. `t` must
 * come from a successful latq_table_init. Fills k_q24[0 … n_gains−1]. Pure; cost:
 * ≤ n_segments compares, one 32-bit and one 64-bit division, n_gains 32×32→64 multiplies.
 */
void latq_table_gain_at(const latq_table_t *t, int32_t vx_q20, int32_t k_q24[LAT_MAX_GAINS]);

#endif /* LATQ_TABLE_H */
