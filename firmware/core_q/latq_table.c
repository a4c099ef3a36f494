/* latq_table.c — float32 table → Q24 rows once, integer K(vx) per cycle (see latq_table.h). */
#include "latq_table.h"

#include "latq_fixed.h"

static bool convert_segment(const lat_table_segment_t *s, latq_table_segment_t *q)
{
    q->n_points = s->n_points;
    q->first_row = s->first_row;
    return latq_from_f32_i32(s->v0_m_s, LATQ_SPEED_FRAC, &q->v0_q20) &&
           latq_from_f32_i32(s->dv_m_s, LATQ_SPEED_FRAC, &q->dv_q20) && q->dv_q20 > 0;
}

bool latq_table_init(const lat_table_t *t, int32_t *gains_q24, uint32_t cap_gains,
                     latq_table_t *out)
{
    const uint32_t max_gains = LAT_MAX_GAINS;
    *out = (latq_table_t){ 0 };
    if (t == NULL || t->n_rows == 0u || t->n_gains > max_gains ||
        (uint64_t)t->n_rows * t->n_gains > cap_gains) {
        return false;
    }
    latq_table_t q = { .gains_q24 = gains_q24, .n_rows = t->n_rows, .n_gains = t->n_gains,
                       .n_delay = t->n_delay, .method = t->params.method, .act_m = t->act_m,
                       .n_segments = t->n_segments };
    bool fits = latq_from_f32_i32(t->v_min_m_s, LATQ_SPEED_FRAC, &q.v_min_q20) &&
                latq_from_f32_i32(t->v_max_m_s, LATQ_SPEED_FRAC, &q.v_max_q20);
    int32_t delay_q24 = 0, lag_q24 = 0;
    uint32_t sat = 0;
    if (fits && t->params.method == LAT_METHOD_DARE_ACTUATOR) {
        fits = t->n_delay <= (uint32_t)LAT_MAX_DELAY_STATES &&
               t->act_m <= (uint32_t)LAT_MAX_DELAY_STATES &&
               latq_from_f32_i32(t->act_phi, LATQ_UNIT_FRAC, &q.act_phi_q30) &&
               latq_from_f32_i32(t->act_g0, LATQ_UNIT_FRAC, &q.act_g0_q30) &&
               latq_from_f32_i32(t->act_g1, LATQ_UNIT_FRAC, &q.act_g1_q30) &&
               latq_from_f32_i32(t->params.actuator_delay_s, LATQ_TIME_FRAC, &delay_q24) &&
               latq_from_f32_i32(t->params.actuator_lag_s, LATQ_TIME_FRAC, &lag_q24);
        /* both < 128 s in Q24 fit an int64 sum; the latency (< 2.2 s in practice) an int32 */
        q.latency_q24 = latq_sat32((int64_t)delay_q24 + lag_q24, &sat);
        fits = fits && sat == 0u;
    }
    for (uint32_t i = 0; fits && i < t->n_segments; i++) {
        fits = convert_segment(&t->segments[i], &q.segments[i]);
    }
    for (uint32_t i = 0; fits && i < t->n_rows * t->n_gains; i++) {
        fits = latq_from_f32_i32(t->rows[i], LATQ_GAIN_FRAC, &gains_q24[i]);
    }
    if (!fits) {
        return false;
    }
    *out = q;
    return true;
}

void latq_table_gain_at(const latq_table_t *t, int32_t vx_q20, int32_t k_q24[LAT_MAX_GAINS])
{
    const int32_t v = vx_q20 < t->v_min_q20 ? t->v_min_q20
                      : vx_q20 > t->v_max_q20 ? t->v_max_q20 : vx_q20;
    uint32_t seg = t->n_segments - 1u;
    while (seg > 0u && v < t->segments[seg].v0_q20) {
        seg--;
    }
    const latq_table_segment_t *s = &t->segments[seg];
    /* v ≥ v0 except for v_min rounding a hair below segment 0's v0: then cell 0, fraction 0 */
    const int64_t from_v0 = (int64_t)v - s->v0_q20;
    const uint32_t above = v > s->v0_q20 ? (uint32_t)from_v0 : 0u;
    const uint32_t dv = (uint32_t)s->dv_q20;
    const uint32_t last_cell = s->n_points - 2u;
    uint32_t cell = above / dv;
    int64_t frac_q30;
    if (cell > last_cell) { /* past the last cell (v_max rounding): its end, as the float clamp */
        cell = last_cell;
        frac_q30 = LATQ_ONE_Q30;
    } else {
        const uint32_t in_cell = above - cell * dv;
        const uint64_t frac = ((uint64_t)in_cell << 30) / dv;
        frac_q30 = (int64_t)frac;
    }
    const size_t row = ((size_t)s->first_row + cell) * t->n_gains;
    const int32_t *lo = &t->gains_q24[row];
    const int32_t *hi = &t->gains_q24[row + t->n_gains];
    for (uint32_t i = 0; i < t->n_gains; i++) {
        const int64_t span = (int64_t)hi[i] - lo[i];
        /* |span| < 2^32, frac ≤ 2^30: the product fits; the result lies between lo and hi */
        k_q24[i] = (int32_t)(lo[i] + latq_round_shift(span * frac_q30, 30));
    }
}
