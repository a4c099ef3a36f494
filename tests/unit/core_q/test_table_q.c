/* test_table_q.c — the Q24 gain table against a float64 reading of the format. */
#include <string.h>

#include "coreq_test.h"
#include "latq_fixed.h"
#include "latq_table.h"

static double gain_fn(double v, unsigned i)
{
    return (i + 1.0) * 0.7 * sin(0.3 * v + i) + 0.05 * v;
}

static const test_segment_t SEGS[] = { { 0.01, 0.2, 30 }, { 5.81, 0.5, 20 }, { 15.31, 2.0, 18 } };

typedef struct {
    uint32_t words[1024];
    lat_table_t f;
    int32_t gains[128 * LAT_N_STATES];
    latq_table_t q;
} tables_t;

static void open_both(tables_t *t)
{
    const size_t len = test_table_build(t->words, sizeof t->words, SEGS, 3, gain_fn);
    assert_int_equal(lat_table_open(&t->f, t->words, len), LAT_TABLE_OK);
    assert_true(latq_table_init(&t->f, t->gains, 128 * LAT_N_STATES, &t->q));
}

/* oracle: clamp, last segment starting at or below v, cell and fraction in double, over the
 * stored Q24 rows */
static double oracle(const latq_table_t *q, double v, unsigned i)
{
    const double vmin = q_to_double(q->v_min_q20, 20), vmax = q_to_double(q->v_max_q20, 20);
    v = fmin(fmax(v, vmin), vmax);
    uint32_t s = 0;
    for (uint32_t k = 1; k < q->n_segments; k++) {
        if (v >= q_to_double(q->segments[k].v0_q20, 20)) {
            s = k;
        }
    }
    const latq_table_segment_t *seg = &q->segments[s];
    const double u = fmax((v - q_to_double(seg->v0_q20, 20)) / q_to_double(seg->dv_q20, 20), 0.0);
    const uint32_t cell = u >= seg->n_points - 2 ? seg->n_points - 2 : (uint32_t)u;
    const double frac = fmin(u - cell, 1.0);
    const double lo = q->gains_q24[(seg->first_row + cell) * q->n_gains + i];
    const double hi = q->gains_q24[(seg->first_row + cell + 1) * q->n_gains + i];
    return (lo + frac * (hi - lo)) / 16777216.0;
}

static void lookup_matches_the_format_within_one_lsb(void **state)
{
    (void)state;
    static tables_t t;
    open_both(&t);
    test_rng_t rng = { 21 };
    for (int n = 0; n < 100000; n++) {
        const double v = n < 1000 ? -1.0 + 0.06 * n : test_rng_uniform(&rng, -2.0, 55.0);
        int32_t vq;
        assert_true(latq_from_f32_i32((float)v, LATQ_SPEED_FRAC, &vq));
        int32_t k[LAT_MAX_GAINS];
        float kf[LAT_MAX_GAINS];
        latq_table_gain_at(&t.q, vq, k);
        lat_table_gain_at(&t.f, (float)q_to_double(vq, 20), kf);
        for (unsigned i = 0; i < 4; i++) {
            const double got = q_to_double(k[i], LATQ_GAIN_FRAC);
            assert_near(got, oracle(&t.q, q_to_double(vq, 20), i), 1.0 / 16777216.0);
            /* and the float core's lookup, within its float32 cell-fraction rounding */
            assert_near(got, kf[i], 1e-5);
        }
    }
}

static void boundary_speeds_use_the_upper_segment(void **state)
{
    (void)state;
    static tables_t t;
    open_both(&t);
    int32_t k[LAT_MAX_GAINS];
    latq_table_gain_at(&t.q, t.q.segments[1].v0_q20, k);
    for (unsigned i = 0; i < 4; i++) {
        assert_int_equal(k[i], t.gains[t.q.segments[1].first_row * LAT_N_STATES + i]);
    }
    latq_table_gain_at(&t.q, INT32_MAX, k); /* clamped to v_max: the last row */
    for (unsigned i = 0; i < 4; i++) {
        assert_int_equal(k[i], t.gains[(t.q.n_rows - 1) * LAT_N_STATES + i]);
    }
}

static double big_gain(double v, unsigned i) { return i == 2 ? 200.0 : v; }

static void init_refuses_what_does_not_fit(void **state)
{
    (void)state;
    static tables_t t;
    open_both(&t);
    latq_table_t q;
    assert_false(latq_table_init(&t.f, t.gains, 10 * LAT_N_STATES, &q)); /* capacity */
    assert_int_equal(q.n_rows, 0);
    static uint32_t words[512];
    const size_t len = test_table_build(words, sizeof words, SEGS, 1, big_gain);
    lat_table_t f;
    assert_int_equal(lat_table_open(&f, words, len), LAT_TABLE_OK);
    assert_false(latq_table_init(&f, t.gains, 128 * LAT_N_STATES, &q)); /* |k| ≥ 128 */
    const lat_table_t closed = { 0 };
    assert_false(latq_table_init(&closed, t.gains, 128 * LAT_N_STATES, &q));
}

/* a boundary speed stored twice (last row of segment 0, first of segment 1) with different
 * gains: v0 of segment 1 reads segment 1's row */
static void a_boundary_speed_reads_the_upper_segment_even_when_its_rows_differ(void **state)
{
    (void)state;
    static tables_t t;
    open_both(&t);
    static float rows[128 * LAT_N_STATES];
    memcpy(rows, t.f.rows, sizeof(float) * t.f.n_rows * t.f.n_gains);
    const uint32_t last0 = t.f.segments[1].first_row - 1u;
    for (unsigned i = 0; i < LAT_N_STATES; i++) {
        rows[last0 * LAT_N_STATES + i] += 1.0f;
    }
    lat_table_t f = t.f;
    f.rows = rows;
    latq_table_t q;
    assert_true(latq_table_init(&f, t.gains, 128 * LAT_N_STATES, &q));
    int32_t k[LAT_MAX_GAINS];
    latq_table_gain_at(&q, q.segments[1].v0_q20, k);
    for (unsigned i = 0; i < LAT_N_STATES; i++) {
        assert_int_equal(k[i], t.gains[(last0 + 1u) * LAT_N_STATES + i]);
    }
}

/* v_min may sit a hair below v0 of segment 0 (lat_table.h's float slack): there the lookup
 * reads row 0 at fraction 0 */
static void a_v_min_below_the_first_grid_speed_reads_row_0(void **state)
{
    (void)state;
    static tables_t t;
    open_both(&t);
    lat_table_t f = t.f;
    f.v_min_m_s = f.segments[0].v0_m_s - ldexpf(2.0f, -20); /* 2 lsb of Q20 below */
    latq_table_t q;
    assert_true(latq_table_init(&f, t.gains, 128 * LAT_N_STATES, &q));
    assert_true(q.v_min_q20 < q.segments[0].v0_q20);
    int32_t k[LAT_MAX_GAINS];
    latq_table_gain_at(&q, INT32_MIN, k); /* clamped to v_min */
    for (unsigned i = 0; i < LAT_N_STATES; i++) {
        assert_int_equal(k[i], t.gains[i]);
    }
}

/* exactly n_rows·n_gains of capacity is enough, and init writes no gain past it; a refused
 * table leaves *out all zero */
static void init_fills_exactly_its_capacity(void **state)
{
    (void)state;
    static tables_t t;
    open_both(&t);
    const uint32_t n = t.f.n_rows * t.f.n_gains;
    static int32_t gains[128 * LAT_N_STATES + 1];
    const int32_t sentinel = 0x5A5A5A5A;
    gains[n] = sentinel;
    latq_table_t q;
    assert_true(latq_table_init(&t.f, gains, n, &q));
    assert_int_equal(gains[n], sentinel);
    assert_int_equal(gains[n - 1], t.gains[n - 1]);
    assert_false(latq_table_init(&t.f, gains, n - 1u, &q));
    assert_null(q.gains_q24);
    assert_int_equal(q.n_rows, 0);
    assert_int_equal(q.n_gains, 0);
}

/* a dare-actuator table of the longest delay the ctx holds (0.16 s: n_delay = act_m = 16,
 * LAT_MAX_GAINS gains a row) is taken, and a lookup fills all of its gains as the float core's */
static void init_takes_the_longest_delay_the_ctx_holds(void **state)
{
    (void)state;
    static uint32_t words[4096];
    const size_t len = test_table_build_method(words, sizeof words, SEGS, 3,
                                               LAT_METHOD_DARE_ACTUATOR, 0.16, gain_fn);
    lat_table_t f;
    assert_int_equal(lat_table_open(&f, words, len), LAT_TABLE_OK);
    assert_int_equal(f.n_delay, LAT_MAX_DELAY_STATES);
    assert_int_equal(f.act_m, LAT_MAX_DELAY_STATES);
    assert_int_equal(f.n_gains, LAT_MAX_GAINS);
    static int32_t gains[68 * LAT_MAX_GAINS];
    latq_table_t q;
    assert_true(latq_table_init(&f, gains, 68 * LAT_MAX_GAINS, &q));
    int32_t k[LAT_MAX_GAINS];
    float kf[LAT_MAX_GAINS];
    const float v = 7.3f;
    int32_t vq;
    assert_true(latq_from_f32_i32(v, LATQ_SPEED_FRAC, &vq));
    latq_table_gain_at(&q, vq, k);
    lat_table_gain_at(&f, v, kf);
    for (unsigned i = 0; i < LAT_MAX_GAINS; i++) {
        assert_near(q_to_double(k[i], LATQ_GAIN_FRAC), kf[i], 1e-5);
    }
}

int run_table_q_tests(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(lookup_matches_the_format_within_one_lsb),
        cmocka_unit_test(boundary_speeds_use_the_upper_segment),
        cmocka_unit_test(init_refuses_what_does_not_fit),
        cmocka_unit_test(a_boundary_speed_reads_the_upper_segment_even_when_its_rows_differ),
        cmocka_unit_test(a_v_min_below_the_first_grid_speed_reads_row_0),
        cmocka_unit_test(init_fills_exactly_its_capacity),
        cmocka_unit_test(init_takes_the_longest_delay_the_ctx_holds),
    };
    return cmocka_run_group_tests_name("table_q", tests, NULL, NULL);
}
