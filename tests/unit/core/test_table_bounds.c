/* test_table_bounds.c — the gain table checks at their exact boundaries (each case names the
 * boundary value the format allows or refuses), and the lookup at segment edges and slacks. */
#include "core_test.h"

#include <string.h>

#define TABLE_CAP_BYTES 16384u
#define HEADER_BYTES 404u

/* The fixture of test_table.c: 0.01 … 2.01 by 0.25 (9 points), then 2.01 … 50.01 by 4 (13). */
static const test_segment_t two_segments[] = { { 0.01, 0.25, 9 }, { 2.01, 4.0, 13 } };

static double linear_gain(double v, unsigned i) { return 0.5 + 0.1 * (i + 1) * v; }

static uint32_t image[TABLE_CAP_BYTES / 4];

static size_t build_fixture(void)
{
    memset(image, 0, sizeof image);
    const size_t len = test_table_build(image, sizeof image, two_segments, 2, linear_gain);
    assert_true(len > 0);
    return len;
}

static void expect_status(const char *name, size_t len, lat_table_status_t expected)
{
    test_table_reseal((uint8_t *)image, len);
    lat_table_t t;
    const lat_table_status_t st = lat_table_open(&t, image, len);
    if (st != expected) {
        fail_msg("%s: got \"%s\", expected \"%s\"", name, lat_table_status_name(st),
                 lat_table_status_name(expected));
    }
}

/* Eight weight rows (the maximum, no unused slot) at increasing speeds are a valid table. */
static void eight_weights_are_allowed(void **state)
{
    (void)state;
    const size_t len = build_fixture();
    uint8_t *b = (uint8_t *)image;
    test_put_u32(b + 80, 8);
    for (unsigned w = 0; w < 8; w++) {
        test_put_f32(b + 84 + 4 * w, 2.0f * (float)w);
        for (unsigned i = 0; i < 4; i++) {
            test_put_f32(b + 116 + 16 * w + 4 * i, (float)(i + w));
        }
        test_put_f32(b + 244 + 4 * w, 1.0f + (float)w);
    }
    expect_status("8 weights", len, LAT_TABLE_OK);
    lat_table_t t;
    assert_int_equal(lat_table_open(&t, image, len), LAT_TABLE_OK);
    assert_int_equal(t.params.n_weights, 8);
    assert_near(t.params.q[7][3], 10.0, 0.0);
    assert_near(t.params.r[7], 8.0, 0.0);
}

/* Each check of a block looks at its first element too. */
static void first_elements_are_checked(void **state)
{
    (void)state;
    size_t len = build_fixture();
    test_put_f32((uint8_t *)image + 116, -1.0f); /* q[0][0] */
    expect_status("q[0][0] < 0", len, LAT_TABLE_ERR_LAYOUT);
    len = build_fixture();
    ((uint8_t *)image)[276 + 2 * 16] = 1u; /* the first byte of the first unused segment */
    expect_status("stray first byte of an unused segment", len, LAT_TABLE_ERR_LAYOUT);
    len = build_fixture();
    ((uint8_t *)image)[84 + 4] = 1u; /* the first byte of the first unused weight speed */
    expect_status("stray first byte of an unused weight speed", len, LAT_TABLE_ERR_LAYOUT);
}

/* A delay of zero is a valid actuator (m = 0, θ = 0); a zero period or a delay just below zero
 * is not, even where the delay bounds m·ts ≤ D ≤ (m + 1)·ts would pass. */
static void zero_delay_and_zero_period(void **state)
{
    (void)state;
    const size_t len = test_table_build_method(image, sizeof image, two_segments, 2,
                                               LAT_METHOD_CARE, 0.0, linear_gain);
    assert_true(len > 0);
    uint8_t *b = (uint8_t *)image;
    assert_int_equal(b[76] | b[77] | b[78] | b[79], 0); /* act_m = 0 */
    expect_status("zero delay", len, LAT_TABLE_OK);
    test_put_f32(b + 56, -1e-8f);
    expect_status("delay -1e-8 s", len, LAT_TABLE_ERR_LAYOUT);
    test_put_f32(b + 56, 0.0f);
    test_put_f32(b + 44, 0.0f);
    expect_status("ts = 0 with zero delay", len, LAT_TABLE_ERR_LAYOUT);
}

/* dare-actuator layouts at the edges of the history-length rules. */
static void actuator_history_edges(void **state)
{
    (void)state;
    const test_segment_t seg[] = { { 0.5, 0.5, 40 } };
    typedef struct {
        const char *name;
        double delay_s;
        uint32_t n_delay, n_gains;
        lat_table_status_t expected;
    } layout_t;
    const layout_t layouts[] = {
        /* no delay at all (g1 = 0, m = 0): still at least one history state */
        { "zero delay without history", 0.0, 0, 5, LAT_TABLE_ERR_LAYOUT },
        { "zero delay, one history state", 0.0, 1, 6, LAT_TABLE_OK },
        /* 25 ms: m = 2 and g1 > 0, so u[k−3] is needed: two states are one short */
        { "act_m 2 = n_delay with g1 > 0", 0.025, 2, 7, LAT_TABLE_ERR_LAYOUT },
        { "act_m 2, three states, g1 > 0", 0.025, 3, 8, LAT_TABLE_OK },
    };
    for (size_t c = 0; c < sizeof layouts / sizeof layouts[0]; c++) {
        const layout_t *l = &layouts[c];
        const size_t len = test_table_build_layout(image, sizeof image, seg, 1,
                                                   LAT_METHOD_DARE_ACTUATOR, l->delay_s,
                                                   l->n_delay, l->n_gains, linear_gain);
        assert_true(len > 0);
        expect_status(l->name, len, l->expected);
    }
}

/* The lower delay bound m·ts ≤ D + 1e-5·ts is inclusive: the largest D short of 3 periods for
 * which the float sum reaches 3·ts exactly still opens. */
static void delay_on_the_lower_bound(void **state)
{
    (void)state;
    const size_t len = build_fixture();
    const float ts = 0.01f, lower = 3.0f * ts;
    float d = lower;
    while (d + 1e-5f * ts >= lower) {
        d = nextafterf(d, 0.0f);
    }
    d = nextafterf(d, 1.0f); /* the smallest D whose sum still reaches the bound */
    assert_true(d < lower);
    assert_near(d + 1e-5f * ts, lower, 0.0); /* the sum lands on the bound itself */
    test_put_f32((uint8_t *)image + 56, d);
    expect_status("delay on the lower bound", len, LAT_TABLE_OK);
}

/* g0 = 1 is allowed (phi tiny, g1 = 0: the DC gain is 1 within its slack). */
static void g0_of_one_is_allowed(void **state)
{
    (void)state;
    const size_t len = build_fixture();
    uint8_t *b = (uint8_t *)image;
    test_put_f32(b + 64, 1e-6f);
    test_put_f32(b + 68, 1.0f);
    test_put_f32(b + 72, 0.0f);
    expect_status("g0 = 1", len, LAT_TABLE_OK);
}

/* Grid speeds at exactly the slack: v0 = 0 against v_min = 1e-5 differ by exactly
 * GRID_REL_TOL · max(1, |v_min|), which is inside. */
static void grid_speeds_on_the_slack(void **state)
{
    (void)state;
    const test_segment_t from_zero[] = { { 0.0, 0.25, 9 }, { 2.0, 4.0, 13 } };
    const size_t len = test_table_build(image, sizeof image, from_zero, 2, linear_gain);
    assert_true(len > 0);
    test_put_f32((uint8_t *)image + 48, 1e-5f);
    expect_status("v_min exactly 1e-5 off", len, LAT_TABLE_OK);
}

/* Eight segments (the maximum) open; zero segments are refused even with every segment block
 * zero; a second segment that does not chain is refused even when v_max follows it. */
static void segment_counts_and_chaining(void **state)
{
    (void)state;
    test_segment_t eight[8];
    for (unsigned s = 0; s < 8; s++) {
        eight[s] = (test_segment_t){ 1.0 + 2.0 * s, 1.0, 3 };
    }
    size_t len = test_table_build(image, sizeof image, eight, 8, linear_gain);
    assert_true(len > 0);
    expect_status("8 segments", len, LAT_TABLE_OK);
    lat_table_t t;
    assert_int_equal(lat_table_open(&t, image, len), LAT_TABLE_OK);
    assert_int_equal(t.n_segments, 8);
    float k[LAT_MAX_GAINS];
    lat_table_gain_at(&t, 16.5f, k);
    assert_near(k[2], linear_gain(16.5, 2), 2e-6);

    len = build_fixture();
    uint8_t *b = (uint8_t *)image;
    b[17] = 0;
    memset(b + 276, 0, 2 * 16);
    expect_status("no segments, blocks zero", len, LAT_TABLE_ERR_LAYOUT);

    len = build_fixture();
    test_put_f32(b + 276 + 16, 2.5f);
    test_put_f32(b + 52, 2.5f + 4.0f * 12.0f);
    expect_status("second segment off the first's end", len, LAT_TABLE_ERR_LAYOUT);
}

/* dv = 0 on a segment that chains (its end is its start) is refused. */
static void zero_dv_that_chains(void **state)
{
    (void)state;
    const test_segment_t flat_first[] = { { 0.01, 0.0, 2 }, { 0.01, 0.25, 9 } };
    const size_t len = test_table_build(image, sizeof image, flat_first, 2, linear_gain);
    assert_true(len > 0);
    expect_status("dv = 0 chaining", len, LAT_TABLE_ERR_LAYOUT);
}

/* An image of a header and nothing else, its total and CRC consistent, is too short. */
static void header_without_crc_is_too_short(void **state)
{
    (void)state;
    (void)build_fixture();
    test_put_u32((uint8_t *)image + 8, HEADER_BYTES);
    test_put_u32((uint8_t *)image + 12, 0);
    expect_status("404-byte image", HEADER_BYTES, LAT_TABLE_ERR_SIZE);
}

/* A table of no rows and no segments (every segment block zero, v_min = 0 so the speed checks
 * would agree with the zeroed segment array) is refused for its segment count. */
static void empty_table_is_refused(void **state)
{
    (void)state;
    (void)build_fixture();
    uint8_t *b = (uint8_t *)image;
    memset(b + HEADER_BYTES, 0, 4);
    test_put_u32(b + 8, HEADER_BYTES + 4);
    test_put_u32(b + 12, 0);
    b[17] = 0;
    memset(b + 276, 0, 2 * 16);
    test_put_f32(b + 48, 0.0f);
    expect_status("no rows, no segments", HEADER_BYTES + 4, LAT_TABLE_ERR_LAYOUT);
}

/* Padding between the certificate and the CRC (total_bytes and the CRC agree with it, every
 * count and block is valid for 21 rows) is refused: the size must follow the counts. */
static void padding_before_the_crc_is_refused(void **state)
{
    (void)state;
    const test_segment_t rows21[] = { { 0.01, 0.25, 9 }, { 2.01, 4.0, 12 } };
    memset(image, 0, sizeof image);
    const size_t len = test_table_build(image, sizeof image, rows21, 2, linear_gain);
    assert_true(len > 0);
    expect_status("21 rows", len, LAT_TABLE_OK);
    const size_t padded = len + 32u;
    memset((uint8_t *)image + len - 4, 0, 36);
    test_put_u32((uint8_t *)image + 8, (uint32_t)padded);
    expect_status("32 bytes before the CRC", padded, LAT_TABLE_ERR_LAYOUT);
}

/* Lookup at the edges: exactly at a segment start it reads that segment's first row (the rows
 * either side of the boundary may differ); at a v_min just below the first grid speed, or a v_max
 * just above the last, it reads the first or last row. */
static void lookup_at_edges(void **state)
{
    (void)state;
    size_t len = build_fixture();
    uint8_t *b = (uint8_t *)image;
    for (unsigned i = 0; i < 4; i++) {
        test_put_f32(b + HEADER_BYTES + 16 * 8 + 4 * i, -100.0f - (float)i); /* row 8 */
    }
    test_table_reseal(b, len);
    lat_table_t t;
    float k[LAT_MAX_GAINS];
    assert_int_equal(lat_table_open(&t, image, len), LAT_TABLE_OK);
    lat_table_gain_at(&t, 2.01f, k);
    for (unsigned i = 0; i < 4; i++) {
        assert_near(k[i], t.rows[9 * 4 + i], 0.0);
    }

    len = build_fixture();
    test_put_f32(b + 48, 0.01f - 5e-6f);
    test_table_reseal(b, len);
    assert_int_equal(lat_table_open(&t, image, len), LAT_TABLE_OK);
    lat_table_gain_at(&t, -1.0f, k);
    for (unsigned i = 0; i < 4; i++) {
        assert_near(k[i], t.rows[i], 0.0);
    }

    len = build_fixture();
    test_put_f32(b + 52, (float)(2.01 + 4.0 * 12) * (1.0f + 0.5e-5f));
    test_table_reseal(b, len);
    assert_int_equal(lat_table_open(&t, image, len), LAT_TABLE_OK);
    lat_table_gain_at(&t, 1e9f, k);
    for (unsigned i = 0; i < 4; i++) {
        const float last = t.rows[21 * 4 + i];
        assert_near(k[i], last, 1e-6 * fabs(last));
    }
}

int run_table_bounds_tests(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(eight_weights_are_allowed),
        cmocka_unit_test(first_elements_are_checked),
        cmocka_unit_test(zero_delay_and_zero_period),
        cmocka_unit_test(actuator_history_edges),
        cmocka_unit_test(delay_on_the_lower_bound),
        cmocka_unit_test(g0_of_one_is_allowed),
        cmocka_unit_test(grid_speeds_on_the_slack),
        cmocka_unit_test(segment_counts_and_chaining),
        cmocka_unit_test(zero_dv_that_chains),
        cmocka_unit_test(header_without_crc_is_too_short),
        cmocka_unit_test(empty_table_is_refused),
        cmocka_unit_test(padding_before_the_crc_is_refused),
        cmocka_unit_test(lookup_at_edges),
    };
    return cmocka_run_group_tests_name("table bounds", tests, NULL, NULL);
}
