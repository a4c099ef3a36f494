/* test_table.c — CRC-32 against zlib; table validation (each corruption) and K(vx) lookup. */
#include "core_test.h"

#include <string.h>
#include <zlib.h>

#include "lat_crc32.h"

#define TABLE_CAP_BYTES 16384u

/* Two segments: 0.01 … 2.01 by 0.25 (9 points), then 2.01 … 50.01 by 4 (13 points). */
static const test_segment_t two_segments[] = { { 0.01, 0.25, 9 }, { 2.01, 4.0, 13 } };

/* A gain that is not linear in v, so interpolation error and bracket choice both show. */
static double curved_gain(double v, unsigned i)
{
    return (i + 1.0) * sqrt(v) - 0.3 * i * v + 0.01 * v * v;
}

typedef struct {
    uint32_t words[TABLE_CAP_BYTES / 4];
    size_t len;
    lat_table_t table;
} table_fixture_t;

static int setup_table(void **state)
{
    static table_fixture_t f;
    memset(&f, 0, sizeof f);
    f.len = test_table_build(f.words, sizeof f.words, two_segments, 2, curved_gain);
    *state = &f;
    return f.len == 0 ? -1 : 0;
}

static void crc32_matches_zlib(void **state)
{
    (void)state;
    assert_int_equal(lat_crc32_update(0, "123456789", 9), 0xCBF43926u);
    assert_int_equal(lat_crc32_update(0, NULL, 0), 0u);
    test_rng_t rng = { 0x1234567u };
    uint8_t buf[1500];
    for (size_t i = 0; i < sizeof buf; i++) {
        buf[i] = (uint8_t)test_rng_uniform(&rng, 0.0, 256.0);
    }
    for (size_t len = 0; len <= sizeof buf; len += 7) {
        const uint32_t expected = (uint32_t)crc32(0L, buf, (uInt)len);
        assert_int_equal(lat_crc32_update(0, buf, len), expected);
        /* chained updates equal one pass, like zlib */
        const size_t half = len / 3;
        assert_int_equal(lat_crc32_update(lat_crc32_update(0, buf, half), buf + half, len - half),
                         expected);
    }
}

static void open_parses_header(void **state)
{
    table_fixture_t *f = *state;
    assert_int_equal(lat_table_open(&f->table, f->words, f->len), LAT_TABLE_OK);
    const lat_table_t *t = &f->table;
    assert_int_equal(t->n_rows, 22);
    assert_int_equal(t->n_segments, 2);
    assert_int_equal(t->segments[1].first_row, 9);
    assert_int_equal(t->segments[1].n_points, 13);
    assert_near(t->segments[1].dv_m_s, 4.0, 0.0);
    assert_near(t->v_min_m_s, 0.01, 1e-9);
    assert_near(t->v_max_m_s, 50.01, 1e-5);
    assert_near(t->params.a_m, 1.015, 1e-7);
    assert_near(t->params.cf_n_rad, -110000.0, 0.0);
    assert_near(t->params.iz_kg_m2, 1536.7, 1e-4);
    assert_int_equal(t->params.n_weights, 1);
    assert_near(t->params.q[0][3], 4.0, 0.0);
    assert_near(t->params.r[0], 10.0, 0.0);
    assert_near(t->params.ts_s, 0.01, 1e-9);
    assert_int_equal(t->params.method, LAT_METHOD_CARE);
    assert_int_equal(t->n_gains, 4);
    assert_int_equal(t->n_delay, 0);
    assert_near(t->params.actuator_delay_s, 0.03, 1e-8);
    assert_near(t->params.actuator_lag_s, 0.1, 1e-8);
    assert_near(t->act_phi, exp(-0.1), 1e-7);
    assert_near(t->act_g0, 1.0 - exp(-0.1), 1e-7);
    assert_near(t->act_g1, 0.0, 0.0);
    assert_int_equal(t->act_m, 3);
    assert_near(t->certificate[21].spectral_radius, 0.5, 0.0);
    assert_near(t->certificate[21].stiffness_factor_high, 2.0, 0.0);
    assert_ptr_equal(t->bytes, (const uint8_t *)f->words);
    assert_ptr_equal((const void *)t->certificate, (const uint8_t *)f->words + 404 + 16 * 22);
}

/* The oracle: find the bracketing grid speeds by scanning every grid point in double, and
 * interpolate the float32 rows in double. */
static double expected_gain(double v, unsigned i)
{
    double lo_v = two_segments[0].v0, lo_k = (float)curved_gain(lo_v, i);
    for (unsigned s = 0; s < 2; s++) {
        for (uint32_t j = 0; j < two_segments[s].n_points; j++) {
            const double gv = two_segments[s].v0 + two_segments[s].dv * j;
            const double gk = (float)curved_gain(gv, i);
            if (gv >= v) {
                if (gv <= lo_v) {
                    return gk;
                }
                return lo_k + (gk - lo_k) * (v - lo_v) / (gv - lo_v);
            }
            lo_v = gv;
            lo_k = gk;
        }
    }
    return lo_k; /* above v_max: clamped */
}

static void lookup_interpolates_and_clamps(void **state)
{
    table_fixture_t *f = *state;
    assert_int_equal(lat_table_open(&f->table, f->words, f->len), LAT_TABLE_OK);
    test_rng_t rng = { 42 };
    float k[LAT_MAX_GAINS];
    for (int n = 0; n < 20000; n++) {
        const float v = (float)test_rng_uniform(&rng, -5.0, 60.0);
        lat_table_gain_at(&f->table, v, k);
        const double vc = fmin(fmax((double)v, 0.01), 50.01);
        for (unsigned i = 0; i < LAT_N_STATES; i++) {
            assert_near(k[i], expected_gain(vc, i), 2e-5 * (1.0 + fabs(expected_gain(vc, i))));
        }
    }
    /* grid points return their row exactly, both sides of the segment boundary agree */
    lat_table_gain_at(&f->table, 2.01f, k);
    assert_near(k[2], (float)curved_gain(2.01, 2), 1e-6);
    lat_table_gain_at(&f->table, 0.76f, k);
    assert_near(k[0], (float)curved_gain(0.76, 0), 1e-6);
    /* clamping at both ends and for NaN */
    lat_table_gain_at(&f->table, -3.0f, k);
    assert_near(k[1], (float)curved_gain(0.01, 1), 0.0);
    lat_table_gain_at(&f->table, NAN, k);
    assert_near(k[1], (float)curved_gain(0.01, 1), 0.0);
    lat_table_gain_at(&f->table, 1e9f, k);
    assert_near(k[3], (float)curved_gain(50.01, 3), 0.0);
    lat_table_gain_at(&f->table, INFINITY, k);
    assert_near(k[3], (float)curved_gain(50.01, 3), 0.0);
}

/* A linear gain is reproduced by linear interpolation to float32 rounding. */
static double linear_gain(double v, unsigned i) { return 0.5 + 0.1 * (i + 1) * v; }

static void lookup_exact_for_linear_gains(void **state)
{
    (void)state;
    static uint32_t words[TABLE_CAP_BYTES / 4];
    const test_segment_t uniform[] = { { 0.01, 0.01, 400 } };
    const size_t len = test_table_build(words, sizeof words, uniform, 1, linear_gain);
    lat_table_t t;
    assert_int_equal(lat_table_open(&t, words, len), LAT_TABLE_OK);
    float k[LAT_MAX_GAINS];
    for (float v = 0.01f; v < 4.0f; v += 0.0037f) {
        lat_table_gain_at(&t, v, k);
        for (unsigned i = 0; i < LAT_N_STATES; i++) {
            assert_near(k[i], linear_gain((double)v, i), 2e-6);
        }
    }
}

/* --- every corruption is rejected with the status of the check it breaks --- */

typedef void (*mutate_fn)(uint8_t *bytes, size_t *len);

static void bad_magic(uint8_t *b, size_t *len) { (void)len; b[3] = 'X'; }
static void bad_version(uint8_t *b, size_t *len) { (void)len; test_put_u16(b + 4, 1); }
static void truncated(uint8_t *b, size_t *len) { (void)b; *len -= 16; }
static void too_short(uint8_t *b, size_t *len) { (void)b; *len = 300; }
static void total_bytes_off(uint8_t *b, size_t *len) { test_put_u32(b + 8, (uint32_t)*len + 16); }
static void flipped_row_bit(uint8_t *b, size_t *len) { (void)len; b[404 + 37] ^= 0x10; }
static void flipped_header_bit(uint8_t *b, size_t *len) { (void)len; b[30] ^= 0x01; }
static void flipped_crc_bit(uint8_t *b, size_t *len) { b[*len - 1] ^= 0x80; }
static void header_bytes_wrong(uint8_t *b, size_t *len) { (void)len; test_put_u16(b + 6, 408); }
static void n_rows_wrong(uint8_t *b, size_t *len) { (void)len; test_put_u32(b + 12, 21); }
static void no_segments(uint8_t *b, size_t *len) { (void)len; b[17] = 0; }
static void too_many_segments(uint8_t *b, size_t *len) { (void)len; b[17] = 9; }
static void bad_method(uint8_t *b, size_t *len) { (void)len; b[16] = 3; }
static void care_with_n_delay(uint8_t *b, size_t *len) { (void)len; b[19] = 1; }
static void rows_gap(uint8_t *b, size_t *len) { (void)len; test_put_u32(b + 276 + 16 + 12, 10); }
static void rows_overlap(uint8_t *b, size_t *len) { (void)len; test_put_u32(b + 276 + 16 + 12, 8); }
static void one_point_segment(uint8_t *b, size_t *len)
{
    (void)len;
    test_put_u32(b + 276 + 8, 1);
}
static void speed_gap(uint8_t *b, size_t *len) { (void)len; test_put_f32(b + 276 + 16, 2.5f); }
static void speeds_decreasing(uint8_t *b, size_t *len)
{
    (void)len;
    test_put_f32(b + 276 + 16, 1.0f);
}
static void zero_dv(uint8_t *b, size_t *len) { (void)len; test_put_f32(b + 276 + 4, 0.0f); }
static void negative_dv(uint8_t *b, size_t *len) { (void)len; test_put_f32(b + 276 + 20, -4.0f); }
/* the second segment runs backwards but chains and ends above v_min: only dv > 0 refuses it */
static void backwards_segment(uint8_t *b, size_t *len)
{
    (void)len;
    test_put_f32(b + 276 + 20, -0.1f);
    test_put_f32(b + 52, 2.01f - 0.1f * 12.0f);
}
static void nan_v0(uint8_t *b, size_t *len) { (void)len; test_put_f32(b + 276, NAN); }
static void v_min_mismatch(uint8_t *b, size_t *len) { (void)len; test_put_f32(b + 48, 0.5f); }
static void v_max_mismatch(uint8_t *b, size_t *len) { (void)len; test_put_f32(b + 52, 40.0f); }
static void unused_segment_set(uint8_t *b, size_t *len)
{
    (void)len;
    test_put_f32(b + 276 + 2 * 16, 50.01f);
}
static void nan_gain(uint8_t *b, size_t *len) { (void)len; test_put_f32(b + 404 + 16 * 5 + 8, NAN); }
static void nan_first_gain(uint8_t *b, size_t *len) { (void)len; test_put_f32(b + 404, NAN); }
/* n_weights 0 with every weight slot zero (so the unused-slot check alone cannot refuse it) */
static void no_weights_all_zero(uint8_t *b, size_t *len)
{
    (void)len;
    test_put_u32(b + 80, 0);
    memset(b + 84, 0, 276 - 84);
}
static void inf_gain(uint8_t *b, size_t *len)
{
    (void)len;
    test_put_f32(b + 404 + 16 * 22 - 4, -INFINITY); /* the last gain of the last row */
}
static void negative_delay(uint8_t *b, size_t *len) { (void)len; test_put_f32(b + 56, -0.01f); }
static void zero_lag(uint8_t *b, size_t *len) { (void)len; test_put_f32(b + 60, 0.0f); }
static void act_m_too_few(uint8_t *b, size_t *len) { (void)len; test_put_u32(b + 76, 1); }
static void act_m_too_many(uint8_t *b, size_t *len) { (void)len; test_put_u32(b + 76, 4); }
static void act_m_too_large(uint8_t *b, size_t *len)
{
    (void)len;
    test_put_u32(b + 76, 17);
    test_put_f32(b + 56, 0.17f);
}
static void dc_gain_not_one(uint8_t *b, size_t *len) { (void)len; test_put_f32(b + 68, 0.1f); }
static void phi_nan(uint8_t *b, size_t *len) { (void)len; test_put_f32(b + 64, NAN); }
static void no_weights(uint8_t *b, size_t *len) { (void)len; test_put_u32(b + 80, 0); }
static void nine_weights(uint8_t *b, size_t *len) { (void)len; test_put_u32(b + 80, 9); }
static void unused_weight_set(uint8_t *b, size_t *len) { (void)len; test_put_f32(b + 244 + 4, 1.0f); }
static void zero_r(uint8_t *b, size_t *len) { (void)len; test_put_f32(b + 244, 0.0f); }
static void negative_q(uint8_t *b, size_t *len) { (void)len; test_put_f32(b + 116 + 4, -1.0f); }
/* two weight rows at the same speed */
static void weight_speeds_not_increasing(uint8_t *b, size_t *len)
{
    (void)len;
    test_put_u32(b + 80, 2);
    test_put_f32(b + 116 + 16, 1.0f);
    test_put_f32(b + 244 + 4, 1.0f);
}
static uint8_t *cert_row(uint8_t *b, unsigned row) { return b + 404 + 16 * 22 + 16 * row; }
static void cert_unstable(uint8_t *b, size_t *len) { (void)len; test_put_f32(cert_row(b, 3), 1.0f); }
static void cert_nan(uint8_t *b, size_t *len) { (void)len; test_put_f32(cert_row(b, 0) + 4, NAN); }
static void cert_negative_margin(uint8_t *b, size_t *len)
{
    (void)len;
    test_put_f32(cert_row(b, 7) + 4, -0.001f);
}
static void cert_low_above_one(uint8_t *b, size_t *len)
{
    (void)len;
    test_put_f32(cert_row(b, 21) + 8, 1.1f);
}
static void cert_high_below_one(uint8_t *b, size_t *len)
{
    (void)len;
    test_put_f32(cert_row(b, 21) + 12, 0.9f);
}

static void cert_negative_radius(uint8_t *b, size_t *len)
{
    (void)len;
    test_put_f32(cert_row(b, 2), -0.1f);
}
static void cert_low_zero(uint8_t *b, size_t *len) { (void)len; test_put_f32(cert_row(b, 4) + 8, 0.0f); }
/* dv = +inf: the only clause that names it (the grid checks after it would see an infinite end) */
static void infinite_dv(uint8_t *b, size_t *len) { (void)len; test_put_f32(b + 276 + 4, INFINITY); }
/* the rows end before n_rows: the second segment is one point short, v_max follows it */
static void rows_short(uint8_t *b, size_t *len)
{
    (void)len;
    test_put_u32(b + 276 + 16 + 8, 12);
    test_put_f32(b + 52, (float)(2.01 + 4.0 * 11));
}
/* A point count that wraps the row counter: 9 + (2^32 − 1) rows is 8 modulo 2^32, and a third
 * segment from row 8 would end exactly at n_rows with speeds that chain (the second segment's
 * end, computed in float as the check does, is the third's start and v_max). Only the bound
 * on each segment's count refuses it. */
static void rows_wrap(uint8_t *b, size_t *len)
{
    (void)len;
    const uint32_t huge = 0xFFFFFFFFu;
    const float end = 2.01f + 4.0f * (float)(huge - 1u);
    b[17] = 3;
    test_put_u32(b + 276 + 16 + 8, huge);
    uint8_t *third = b + 276 + 2 * 16;
    test_put_f32(third, end);
    test_put_f32(third + 4, 4.0f);
    test_put_u32(third + 8, 14);
    test_put_u32(third + 12, 8);
    test_put_f32(b + 52, end + 4.0f * 13.0f);
}
static void weight_speed_nan(uint8_t *b, size_t *len) { (void)len; test_put_f32(b + 84, NAN); }
static void q_infinite(uint8_t *b, size_t *len) { (void)len; test_put_f32(b + 116 + 8, INFINITY); }
static void r_infinite(uint8_t *b, size_t *len) { (void)len; test_put_f32(b + 244, INFINITY); }
static void unused_weight_speed_set(uint8_t *b, size_t *len)
{
    (void)len;
    test_put_f32(b + 84 + 4, 1.0f);
}
static void unused_q_set(uint8_t *b, size_t *len) { (void)len; test_put_f32(b + 116 + 16 + 4, 1.0f); }
static void zero_ts(uint8_t *b, size_t *len) { (void)len; test_put_f32(b + 44, 0.0f); }
static void v_min_nan(uint8_t *b, size_t *len) { (void)len; test_put_f32(b + 48, NAN); }
static void v_max_infinite(uint8_t *b, size_t *len) { (void)len; test_put_f32(b + 52, INFINITY); }
/* n_rows so large that the certificate would start beyond the image */
static void n_rows_huge(uint8_t *b, size_t *len) { (void)len; test_put_u32(b + 12, 0x10000000u); }
/* An actuator model that sums to 1 (the DC gain check passes) but has one coefficient out of
 * its range; the fixture's 30 ms on a 10 ms period is m = 3, θ = 0. */
static void put_model(uint8_t *b, float phi, float g0, float g1)
{
    test_put_f32(b + 64, phi);
    test_put_f32(b + 68, g0);
    test_put_f32(b + 72, g1);
}
static void phi_zero(uint8_t *b, size_t *len) { (void)len; put_model(b, 0.0f, 1.0f, 0.0f); }
static void phi_one(uint8_t *b, size_t *len) { (void)len; put_model(b, 1.0f, 1e-7f, 0.0f); }
static void g0_zero(uint8_t *b, size_t *len) { (void)len; put_model(b, 0.99f, 0.0f, 0.01f); }
static void g0_above_one(uint8_t *b, size_t *len) { (void)len; put_model(b, 1e-8f, 1.000005f, 0.0f); }
static void g1_negative(uint8_t *b, size_t *len) { (void)len; put_model(b, 0.9f, 0.11f, -0.01f); }
static void g1_one(uint8_t *b, size_t *len) { (void)len; put_model(b, 1e-7f, 1e-7f, 1.0f); }

typedef struct {
    const char *name;
    mutate_fn mutate;
    bool reseal; /* recompute the CRC so that the check after it is reached */
    lat_table_status_t expected;
} corruption_t;

static const corruption_t corruptions[] = {
    { "bad magic", bad_magic, true, LAT_TABLE_ERR_MAGIC },
    { "bad version", bad_version, true, LAT_TABLE_ERR_VERSION },
    { "truncated", truncated, false, LAT_TABLE_ERR_SIZE },
    { "shorter than a header", too_short, false, LAT_TABLE_ERR_SIZE },
    { "total_bytes off", total_bytes_off, true, LAT_TABLE_ERR_SIZE },
    { "row bit flipped", flipped_row_bit, false, LAT_TABLE_ERR_CRC },
    { "header bit flipped", flipped_header_bit, false, LAT_TABLE_ERR_CRC },
    { "CRC bit flipped", flipped_crc_bit, false, LAT_TABLE_ERR_CRC },
    { "header_bytes wrong", header_bytes_wrong, true, LAT_TABLE_ERR_LAYOUT },
    { "n_rows wrong", n_rows_wrong, true, LAT_TABLE_ERR_LAYOUT },
    { "no segments", no_segments, true, LAT_TABLE_ERR_LAYOUT },
    { "9 segments", too_many_segments, true, LAT_TABLE_ERR_LAYOUT },
    { "method 3", bad_method, true, LAT_TABLE_ERR_LAYOUT },
    { "CARE with n_delay 1", care_with_n_delay, true, LAT_TABLE_ERR_LAYOUT },
    { "row gap", rows_gap, true, LAT_TABLE_ERR_LAYOUT },
    { "row overlap", rows_overlap, true, LAT_TABLE_ERR_LAYOUT },
    { "1-point segment", one_point_segment, true, LAT_TABLE_ERR_LAYOUT },
    { "speed gap", speed_gap, true, LAT_TABLE_ERR_LAYOUT },
    { "speeds decreasing", speeds_decreasing, true, LAT_TABLE_ERR_LAYOUT },
    { "dv = 0", zero_dv, true, LAT_TABLE_ERR_LAYOUT },
    { "dv < 0", negative_dv, true, LAT_TABLE_ERR_LAYOUT },
    { "v0 NaN", nan_v0, true, LAT_TABLE_ERR_LAYOUT },
    { "segment running backwards", backwards_segment, true, LAT_TABLE_ERR_LAYOUT },
    { "v_min mismatch", v_min_mismatch, true, LAT_TABLE_ERR_LAYOUT },
    { "v_max mismatch", v_max_mismatch, true, LAT_TABLE_ERR_LAYOUT },
    { "unused segment set", unused_segment_set, true, LAT_TABLE_ERR_LAYOUT },
    { "NaN gain", nan_gain, true, LAT_TABLE_ERR_LAYOUT },
    { "NaN first gain", nan_first_gain, true, LAT_TABLE_ERR_LAYOUT },
    { "no weights, slots zero", no_weights_all_zero, true, LAT_TABLE_ERR_LAYOUT },
    { "-inf gain", inf_gain, true, LAT_TABLE_ERR_LAYOUT },
    { "negative delay", negative_delay, true, LAT_TABLE_ERR_LAYOUT },
    { "zero lag", zero_lag, true, LAT_TABLE_ERR_LAYOUT },
    { "act_m 1 for 30 ms", act_m_too_few, true, LAT_TABLE_ERR_LAYOUT },
    { "act_m 4 for 30 ms", act_m_too_many, true, LAT_TABLE_ERR_LAYOUT },
    { "act_m 17", act_m_too_large, true, LAT_TABLE_ERR_LAYOUT },
    { "phi + g0 + g1 != 1", dc_gain_not_one, true, LAT_TABLE_ERR_LAYOUT },
    { "phi NaN", phi_nan, true, LAT_TABLE_ERR_LAYOUT },
    { "no weights", no_weights, true, LAT_TABLE_ERR_LAYOUT },
    { "9 weights", nine_weights, true, LAT_TABLE_ERR_LAYOUT },
    { "unused weight set", unused_weight_set, true, LAT_TABLE_ERR_LAYOUT },
    { "r = 0", zero_r, true, LAT_TABLE_ERR_LAYOUT },
    { "q < 0", negative_q, true, LAT_TABLE_ERR_LAYOUT },
    { "weight speeds not increasing", weight_speeds_not_increasing, true, LAT_TABLE_ERR_LAYOUT },
    { "certificate rho = 1", cert_unstable, true, LAT_TABLE_ERR_LAYOUT },
    { "certificate NaN", cert_nan, true, LAT_TABLE_ERR_LAYOUT },
    { "certificate margin < 0", cert_negative_margin, true, LAT_TABLE_ERR_LAYOUT },
    { "certificate low > 1", cert_low_above_one, true, LAT_TABLE_ERR_LAYOUT },
    { "certificate high < 1", cert_high_below_one, true, LAT_TABLE_ERR_LAYOUT },
    { "certificate rho < 0", cert_negative_radius, true, LAT_TABLE_ERR_LAYOUT },
    { "certificate low = 0", cert_low_zero, true, LAT_TABLE_ERR_LAYOUT },
    { "dv = inf", infinite_dv, true, LAT_TABLE_ERR_LAYOUT },
    { "rows short of n_rows", rows_short, true, LAT_TABLE_ERR_LAYOUT },
    { "point count wraps the rows", rows_wrap, true, LAT_TABLE_ERR_LAYOUT },
    { "weight speed NaN", weight_speed_nan, true, LAT_TABLE_ERR_LAYOUT },
    { "q = inf", q_infinite, true, LAT_TABLE_ERR_LAYOUT },
    { "r = inf", r_infinite, true, LAT_TABLE_ERR_LAYOUT },
    { "unused weight speed set", unused_weight_speed_set, true, LAT_TABLE_ERR_LAYOUT },
    { "unused q set", unused_q_set, true, LAT_TABLE_ERR_LAYOUT },
    { "ts = 0", zero_ts, true, LAT_TABLE_ERR_LAYOUT },
    { "v_min NaN", v_min_nan, true, LAT_TABLE_ERR_LAYOUT },
    { "v_max inf", v_max_infinite, true, LAT_TABLE_ERR_LAYOUT },
    { "n_rows beyond the image", n_rows_huge, true, LAT_TABLE_ERR_LAYOUT },
    { "phi = 0", phi_zero, true, LAT_TABLE_ERR_LAYOUT },
    { "phi = 1", phi_one, true, LAT_TABLE_ERR_LAYOUT },
    { "g0 = 0", g0_zero, true, LAT_TABLE_ERR_LAYOUT },
    { "g0 > 1", g0_above_one, true, LAT_TABLE_ERR_LAYOUT },
    { "g1 < 0", g1_negative, true, LAT_TABLE_ERR_LAYOUT },
    { "g1 = 1", g1_one, true, LAT_TABLE_ERR_LAYOUT },
};

static void open_rejects_each_corruption(void **state)
{
    table_fixture_t *f = *state;
    static uint32_t copy[TABLE_CAP_BYTES / 4];
    for (size_t c = 0; c < sizeof corruptions / sizeof corruptions[0]; c++) {
        memcpy(copy, f->words, f->len);
        size_t len = f->len;
        corruptions[c].mutate((uint8_t *)copy, &len);
        if (corruptions[c].reseal) {
            test_table_reseal((uint8_t *)copy, len);
        }
        lat_table_t t;
        memset(&t, 0xA5, sizeof t);
        const lat_table_status_t st = lat_table_open(&t, copy, len);
        if (st != corruptions[c].expected) {
            fail_msg("%s: got \"%s\", expected \"%s\"", corruptions[c].name,
                     lat_table_status_name(st), lat_table_status_name(corruptions[c].expected));
        }
        assert_int_equal(t.n_rows, 0);
    }
    /* the untouched image still opens, so each failure above came from its mutation */
    lat_table_t t;
    assert_int_equal(lat_table_open(&t, f->words, f->len), LAT_TABLE_OK);
}

static void open_rejects_null_and_misaligned(void **state)
{
    table_fixture_t *f = *state;
    lat_table_t t;
    assert_int_equal(lat_table_open(&t, NULL, f->len), LAT_TABLE_ERR_SIZE);
    static uint32_t shifted[TABLE_CAP_BYTES / 4 + 1];
    uint8_t *odd = (uint8_t *)shifted + 2;
    memcpy(odd, f->words, f->len);
    assert_int_equal(lat_table_open(&t, odd, f->len), LAT_TABLE_ERR_LAYOUT);
    assert_int_equal(t.n_rows, 0);
}

/* gain i of a dare-actuator row: distinct per gain, linear in v (exactly interpolated) */
static double actuator_gain(double v, unsigned i) { return 0.25 * (i + 1) + 0.01 * i * v; }

static void actuator_table_opens_and_fills_n_gains(void **state)
{
    (void)state;
    static uint32_t words[TABLE_CAP_BYTES / 4];
    const test_segment_t seg[] = { { 0.5, 0.5, 40 } };
    /* 25 ms at 10 ms: m = 2, θ = 5 ms, three history states, g1 ≠ 0 */
    const size_t len = test_table_build_method(words, sizeof words, seg, 1,
                                               LAT_METHOD_DARE_ACTUATOR, 0.025, actuator_gain);
    lat_table_t t;
    assert_int_equal(lat_table_open(&t, words, len), LAT_TABLE_OK);
    assert_int_equal(t.params.method, LAT_METHOD_DARE_ACTUATOR);
    assert_int_equal(t.n_delay, 3);
    assert_int_equal(t.n_gains, 8);
    assert_int_equal(t.act_m, 2);
    assert_near(t.act_g1, exp(-0.05) * (1.0 - exp(-0.05)), 1e-7);
    assert_near(t.act_phi + t.act_g0 + t.act_g1, 1.0, 1e-6);
    float k[LAT_MAX_GAINS];
    for (unsigned i = 0; i < LAT_MAX_GAINS; i++) {
        k[i] = -7.0f;
    }
    lat_table_gain_at(&t, 7.3f, k);
    for (unsigned i = 0; i < LAT_MAX_GAINS; i++) {
        if (i < 8u) {
            assert_near(k[i], actuator_gain(7.3, i), 2e-6);
        } else {
            assert_near(k[i], -7.0, 0.0); /* beyond n_gains: untouched */
        }
    }
    assert_string_equal(lat_table_method_name(t.params.method), "dare-actuator");

    /* the delay chain must hold u[k−m−1] when g1 ≠ 0, and n_gains must be 5 + n_delay */
    static uint32_t copy[TABLE_CAP_BYTES / 4];
    memcpy(copy, words, len);
    uint8_t *b = (uint8_t *)copy;
    test_put_u32(b + 76, 3); /* act_m = n_delay with g1 ≠ 0 (and D < 3·ts) */
    test_table_reseal(b, len);
    assert_int_equal(lat_table_open(&t, copy, len), LAT_TABLE_ERR_LAYOUT);
    memcpy(copy, words, len);
    b[19] = 2; /* n_delay 2 with 8 gains */
    test_table_reseal(b, len);
    assert_int_equal(lat_table_open(&t, copy, len), LAT_TABLE_ERR_LAYOUT);
    memcpy(copy, words, len);
    b[19] = 0;
    b[18] = 5; /* no history at all */
    test_table_reseal(b, len);
    assert_int_equal(lat_table_open(&t, copy, len), LAT_TABLE_ERR_LAYOUT);
}

/* The layout counts against the method, with tables whose size follows the counts (so the
 * total-bytes check passes and the count checks are the ones that refuse). */
static void counts_must_match_the_method(void **state)
{
    (void)state;
    static uint32_t words[TABLE_CAP_BYTES / 4];
    const test_segment_t seg[] = { { 0.5, 0.5, 40 } };
    typedef struct {
        const char *name;
        lat_method_t method;
        double delay_s;
        uint32_t n_delay, n_gains;
        lat_table_status_t expected;
    } layout_t;
    const layout_t layouts[] = {
        { "care with 5 gains", LAT_METHOD_CARE, 0.03, 0, 5, LAT_TABLE_ERR_LAYOUT },
        { "dare-actuator without history", LAT_METHOD_DARE_ACTUATOR, 0.004, 0, 5,
          LAT_TABLE_ERR_LAYOUT },
        { "dare-actuator with 17 history states", LAT_METHOD_DARE_ACTUATOR, 0.165, 17, 22,
          LAT_TABLE_ERR_LAYOUT },
        { "act_m 3 beyond 2 history states", LAT_METHOD_DARE_ACTUATOR, 0.03, 2, 7,
          LAT_TABLE_ERR_LAYOUT },
        /* a delay of whole periods: g1 = 0, so the history may end at u[k−m] */
        { "act_m 3 = n_delay with g1 = 0", LAT_METHOD_DARE_ACTUATOR, 0.03, 3, 8, LAT_TABLE_OK },
        { "16 history states", LAT_METHOD_DARE_ACTUATOR, 0.155, 16, 21, LAT_TABLE_OK },
    };
    for (size_t c = 0; c < sizeof layouts / sizeof layouts[0]; c++) {
        const layout_t *l = &layouts[c];
        const size_t len = test_table_build_layout(words, sizeof words, seg, 1, l->method,
                                                   l->delay_s, l->n_delay, l->n_gains,
                                                   actuator_gain);
        assert_true(len > 0);
        lat_table_t t;
        const lat_table_status_t st = lat_table_open(&t, words, len);
        if (st != l->expected) {
            fail_msg("%s: got \"%s\", expected \"%s\"", l->name, lat_table_status_name(st),
                     lat_table_status_name(l->expected));
        }
        if (st == LAT_TABLE_OK) {
            assert_int_equal(t.n_delay, l->n_delay);
            assert_int_equal(t.n_gains, l->n_gains);
            /* a history that ends at u[k−m] leaves no room for g1 */
            assert_int_equal(t.act_m == t.n_delay, !(t.act_g1 > 0.0f));
        }
    }
}

/* Method 1 is the discrete lecture law: four gains, no history, and its own name. */
static void dare_table_opens(void **state)
{
    (void)state;
    static uint32_t words[TABLE_CAP_BYTES / 4];
    const size_t len = test_table_build_method(words, sizeof words, two_segments, 2,
                                               LAT_METHOD_DARE, 0.03, curved_gain);
    lat_table_t t;
    assert_int_equal(lat_table_open(&t, words, len), LAT_TABLE_OK);
    assert_int_equal(t.params.method, LAT_METHOD_DARE);
    assert_int_equal(t.n_gains, 4);
    assert_string_equal(lat_table_method_name(t.params.method), "dare");
    assert_string_equal(lat_table_method_name(LAT_METHOD_CARE), "care");
    /* a value no table carries (the parser maps bytes to the three methods) */
    assert_string_equal(lat_table_method_name((lat_method_t)7), "?");
}

/* A grid narrower than the speed slack: 100 … 100.0001 m/s chains with v_min = v_max = 100
 * within GRID_REL_TOL, and only v_min < v_max refuses the empty speed range. */
static void empty_speed_range_is_refused(void **state)
{
    (void)state;
    static uint32_t words[TABLE_CAP_BYTES / 4];
    const test_segment_t narrow[] = { { 100.0, 1e-4, 2 } };
    const size_t len = test_table_build(words, sizeof words, narrow, 1, linear_gain);
    lat_table_t t;
    assert_int_equal(lat_table_open(&t, words, len), LAT_TABLE_OK);
    test_put_f32((uint8_t *)words + 52, 100.0f);
    test_table_reseal((uint8_t *)words, len);
    assert_int_equal(lat_table_open(&t, words, len), LAT_TABLE_ERR_LAYOUT);
}

/* The slacks of lat_table.h, each from both sides: grid speeds agree to 1e-5 relative (an
 * absolute 1e-5 below 1 m/s), act_m·ts ≤ D ≤ (act_m + 1)·ts to 1e-5·ts, the DC gain to 1e-5. */
typedef struct {
    const char *name;
    unsigned offset;
    float value;
    lat_table_status_t expected;
} slack_case_t;

static void slacks_of_the_checks(void **state)
{
    table_fixture_t *f = *state;
    const float v_max = (float)(2.01 + 4.0 * 12), g0 = (float)(1.0 - exp(-0.1));
    const slack_case_t cases[] = {
        { "v_max 0.5e-5 relative high", 52, v_max * (1.0f + 0.5e-5f), LAT_TABLE_OK },
        { "v_max 2e-5 relative high", 52, v_max * (1.0f + 2e-5f), LAT_TABLE_ERR_LAYOUT },
        { "v_max 2e-5 relative low", 52, v_max * (1.0f - 2e-5f), LAT_TABLE_ERR_LAYOUT },
        { "v_min 5e-6 m/s high", 48, 0.01f + 5e-6f, LAT_TABLE_OK },
        { "v_min 2e-5 m/s high", 48, 0.01f + 2e-5f, LAT_TABLE_ERR_LAYOUT },
        { "delay 0.5e-5 periods short", 56, 0.03f - 0.5e-7f, LAT_TABLE_OK },
        { "delay 2e-5 periods short", 56, 0.03f - 2e-7f, LAT_TABLE_ERR_LAYOUT },
        { "delay 0.5e-5 beyond 4 periods", 56, 0.04f * (1.0f + 0.5e-5f), LAT_TABLE_OK },
        { "delay 2e-5 beyond 4 periods", 56, 0.04f * (1.0f + 2e-5f), LAT_TABLE_ERR_LAYOUT },
        /* the bound itself, computed as the check does (float, no contraction): inclusive */
        { "delay on the upper bound", 56, 4.0f * 0.01f * (1.0f + 1e-5f), LAT_TABLE_OK },
        { "DC gain 0.5e-5 high", 68, g0 + 0.5e-5f, LAT_TABLE_OK },
        { "DC gain 2e-5 high", 68, g0 + 2e-5f, LAT_TABLE_ERR_LAYOUT },
        { "DC gain 2e-5 low", 68, g0 - 2e-5f, LAT_TABLE_ERR_LAYOUT },
    };
    static uint32_t copy[TABLE_CAP_BYTES / 4];
    for (size_t c = 0; c < sizeof cases / sizeof cases[0]; c++) {
        memcpy(copy, f->words, f->len);
        test_put_f32((uint8_t *)copy + cases[c].offset, cases[c].value);
        test_table_reseal((uint8_t *)copy, f->len);
        lat_table_t t;
        const lat_table_status_t st = lat_table_open(&t, copy, f->len);
        if (st != cases[c].expected) {
            fail_msg("%s: got \"%s\", expected \"%s\"", cases[c].name, lat_table_status_name(st),
                     lat_table_status_name(cases[c].expected));
        }
    }
}

/* Two weight rows at increasing speeds are read back as written. */
static void second_weight_row_is_read(void **state)
{
    table_fixture_t *f = *state;
    static uint32_t copy[TABLE_CAP_BYTES / 4];
    memcpy(copy, f->words, f->len);
    uint8_t *b = (uint8_t *)copy;
    test_put_u32(b + 80, 2);
    test_put_f32(b + 84 + 4, 12.5f);
    const float q1[] = { 0.5f, 0.0f, 7.0f, 0.25f };
    for (unsigned i = 0; i < 4; i++) {
        test_put_f32(b + 116 + 16 + 4 * i, q1[i]);
    }
    test_put_f32(b + 244 + 4, 3.0f);
    test_table_reseal(b, f->len);
    lat_table_t t;
    assert_int_equal(lat_table_open(&t, copy, f->len), LAT_TABLE_OK);
    assert_int_equal(t.params.n_weights, 2);
    assert_near(t.params.weight_speeds_m_s[0], 0.0, 0.0);
    assert_near(t.params.weight_speeds_m_s[1], 12.5, 0.0);
    for (unsigned i = 0; i < 4; i++) {
        assert_near(t.params.q[0][i], i + 1.0, 0.0);
        assert_near(t.params.q[1][i], q1[i], 0.0);
    }
    assert_near(t.params.r[1], 3.0, 0.0);
    assert_near(t.params.weight_speeds_m_s[2], 0.0, 0.0);
}

/* The certificate's closed bounds are inclusive: stiffness factors of exactly 1 (no margin on
 * either side) and a zero delay margin are a valid certificate. */
static void certificate_bounds_are_inclusive(void **state)
{
    table_fixture_t *f = *state;
    static uint32_t copy[TABLE_CAP_BYTES / 4];
    memcpy(copy, f->words, f->len);
    uint8_t *row = (uint8_t *)copy + 404 + 16 * 22 + 16 * 5;
    test_put_f32(row, 0.0f);
    test_put_f32(row + 4, 0.0f);
    test_put_f32(row + 8, 1.0f);
    test_put_f32(row + 12, 1.0f);
    test_table_reseal((uint8_t *)copy, f->len);
    lat_table_t t;
    assert_int_equal(lat_table_open(&t, copy, f->len), LAT_TABLE_OK);
    assert_near(t.certificate[5].stiffness_factor_high, 1.0, 0.0);
}

/* An image of exactly a header and a CRC is long enough to be read (its layout is refused:
 * no rows, no segments), one byte less is too short. */
static void header_only_image_is_read(void **state)
{
    table_fixture_t *f = *state;
    static uint32_t copy[TABLE_CAP_BYTES / 4];
    memcpy(copy, f->words, 404);
    uint8_t *b = (uint8_t *)copy;
    test_put_u32(b + 8, 408);
    test_put_u32(b + 12, 0);
    test_table_reseal(b, 408);
    lat_table_t t;
    assert_int_equal(lat_table_open(&t, copy, 408), LAT_TABLE_ERR_LAYOUT);
    assert_int_equal(lat_table_open(&t, copy, 407), LAT_TABLE_ERR_SIZE);
}

static void status_names_are_distinct(void **state)
{
    (void)state;
    const lat_table_status_t all[] = { LAT_TABLE_OK, LAT_TABLE_ERR_SIZE, LAT_TABLE_ERR_MAGIC,
                                       LAT_TABLE_ERR_VERSION, LAT_TABLE_ERR_CRC,
                                       LAT_TABLE_ERR_LAYOUT };
    for (size_t i = 0; i < 6; i++) {
        assert_non_null(lat_table_status_name(all[i]));
        for (size_t j = 0; j < i; j++) {
            assert_string_not_equal(lat_table_status_name(all[i]), lat_table_status_name(all[j]));
        }
    }
    assert_string_equal(lat_table_status_name(LAT_TABLE_ERR_CRC), "CRC mismatch");
    /* a value outside the enum (a caller's corrupted status) still gets a name */
    assert_string_equal(lat_table_status_name((lat_table_status_t)99), "unknown status");
}

int run_table_tests(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(crc32_matches_zlib),
        cmocka_unit_test_setup(open_parses_header, setup_table),
        cmocka_unit_test_setup(lookup_interpolates_and_clamps, setup_table),
        cmocka_unit_test(lookup_exact_for_linear_gains),
        cmocka_unit_test_setup(open_rejects_each_corruption, setup_table),
        cmocka_unit_test_setup(open_rejects_null_and_misaligned, setup_table),
        cmocka_unit_test(actuator_table_opens_and_fills_n_gains),
        cmocka_unit_test(counts_must_match_the_method),
        cmocka_unit_test(dare_table_opens),
        cmocka_unit_test(empty_speed_range_is_refused),
        cmocka_unit_test_setup(second_weight_row_is_read, setup_table),
        cmocka_unit_test_setup(slacks_of_the_checks, setup_table),
        cmocka_unit_test_setup(certificate_bounds_are_inclusive, setup_table),
        cmocka_unit_test_setup(header_only_image_is_read, setup_table),
        cmocka_unit_test(status_names_are_distinct),
    };
    return cmocka_run_group_tests_name("table", tests, NULL, NULL);
}
