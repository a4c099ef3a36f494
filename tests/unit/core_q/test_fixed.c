/* test_fixed.c — saturating primitives, float32 → Q conversion and binary angles against
 * double-precision oracles. */
#include <float.h>
#include <string.h>

#include "coreq_test.h"
#include "latq_fixed.h"

static void sat32_clamps_and_counts(void **state)
{
    (void)state;
    uint32_t sat = 0;
    assert_int_equal(latq_sat32((int64_t)INT32_MAX + 1, &sat), INT32_MAX);
    assert_int_equal(latq_sat32((int64_t)INT32_MIN - 5, &sat), INT32_MIN);
    assert_int_equal(latq_sat32(-7, &sat), -7);
    assert_int_equal(sat, 2);
    assert_int_equal(latq_add(INT32_MAX, 1, &sat), INT32_MAX);
    assert_int_equal(latq_sub(INT32_MIN, 1, &sat), INT32_MIN);
    assert_int_equal(latq_add(5, -9, &sat), -4);
    assert_int_equal(sat, 4);
    assert_int_equal(latq_add64(INT64_MAX, 1, &sat), INT64_MAX);
    assert_int_equal(latq_add64(-INT64_MAX, -2, &sat), -INT64_MAX);
    assert_int_equal(sat, 6);
    assert_int_equal(latq_add64(1, INT64_MAX, &sat), INT64_MAX); /* the smallest positive a */
    assert_int_equal(sat, 7);
    /* the limits themselves fit: no saturation counted */
    assert_int_equal(latq_sat32(INT32_MAX, &sat), INT32_MAX);
    assert_int_equal(latq_sat32(INT32_MIN, &sat), INT32_MIN);
    assert_int_equal(sat, 7);
}

static void mul_rounds_to_nearest(void **state)
{
    (void)state;
    uint32_t sat = 0;
    test_rng_t rng = { 11 };
    for (int i = 0; i < 100000; i++) {
        const int32_t a = (int32_t)test_rng_uniform(&rng, -2147483648.0, 2147483647.0);
        const int32_t b = (int32_t)test_rng_uniform(&rng, -2147483648.0, 2147483647.0);
        const unsigned shift = 31u + (unsigned)(i % 3);
        /* exact oracle: long double holds the 62-bit product exactly on x86-64 */
        const long double exact = (long double)a * (long double)b / ldexpl(1.0L, (int)shift);
        const int32_t got = latq_mul(a, b, shift, &sat);
        assert_true(fabsl((long double)got - exact) <= 0.5L);
    }
    assert_int_equal(sat, 0);
    assert_int_equal(latq_mul(INT32_MIN, INT32_MIN, 30, &sat), INT32_MAX);
    assert_int_equal(sat, 1);
    assert_int_equal(latq_dot2(INT32_MIN, INT32_MIN, INT32_MIN, INT32_MIN, 1, &sat), INT32_MAX);
    assert_true(sat >= 2);
    sat = 0;
    assert_int_equal(latq_narrow(-((int64_t)3 << 40), 20, &sat), -(3 << 20));
    assert_int_equal(sat, 0);
}

/* the arithmetic right shift in defined C: ⌊v / 2^shift⌋, oracle floorl (exact: 64-bit
 * mantissa, and a power-of-two division is exact) */
static void asr64_is_the_floor_of_the_quotient(void **state)
{
    (void)state;
    const int64_t edges[] = { INT64_MIN, INT64_MIN + 1, -3, -2, -1, 0, 1, 2, 3, INT64_MAX };
    test_rng_t rng = { 64 };
    for (int i = 0; i < 64 * 200 + 10 * 64; i++) {
        const unsigned shift = (unsigned)(i % 64);
        const int64_t v = i < 10 * 64 ? edges[i / 64]
                                      : (int64_t)ldexp(test_rng_uniform(&rng, -1.0, 1.0),
                                                       (int)test_rng_uniform(&rng, 0.0, 63.0));
        const long double want = floorl((long double)v / ldexpl(1.0L, (int)shift));
        assert_true(latq_asr64(v, shift) == (int64_t)want);
    }
    assert_int_equal(latq_asr64(-1, 63), -1);
    assert_int_equal(latq_asr64(INT64_MIN, 63), -1);
    assert_int_equal(latq_asr64(-5, 1), -3); /* towards −∞, not towards 0 */
}

/* latq_narrow takes any int64: beyond ±2^62 it skips the rounding add (which could overflow)
 * and saturates; the oracle is the rounded quotient in long double (exact: 64-bit mantissa) */
static void narrow_handles_the_whole_int64_range(void **state)
{
    (void)state;
    const int64_t big = (int64_t)1 << 62;
    const int64_t vs[] = { INT64_MIN, -big - 1, -big, -big + 1, big - 1, big, INT64_MAX,
                           -((int64_t)1 << 51) - 1, ((int64_t)1 << 51) - 1 };
    for (size_t i = 0; i < sizeof vs / sizeof vs[0]; i++) {
        for (unsigned shift = 1; shift <= 62; shift += 10) {
            const long double q = floorl((long double)vs[i] / ldexpl(1.0L, (int)shift) + 0.5L);
            const int32_t want = q > INT32_MAX ? INT32_MAX : q < INT32_MIN ? INT32_MIN : (int32_t)q;
            uint32_t sat = 0;
            assert_int_equal(latq_narrow(vs[i], shift, &sat), want);
            assert_int_equal(sat, q > INT32_MAX || q < INT32_MIN ? 1u : 0u);
        }
    }
}

/* float32 → Q: the double product x·2^frac is exact, so the oracle is its rounding */
static void from_f32_is_exact_rounding(void **state)
{
    (void)state;
    test_rng_t rng = { 5 };
    for (int i = 0; i < 200000; i++) {
        const float x = (float)(test_rng_uniform(&rng, -1.0, 1.0) *
                                ldexp(1.0, (int)test_rng_uniform(&rng, -30.0, 30.0)));
        const unsigned frac = (unsigned)test_rng_uniform(&rng, 0.0, 40.0);
        const double scaled = ldexp((double)x, (int)frac);
        int64_t got;
        const bool ok = latq_from_f32(x, frac, &got);
        if (fabs(scaled) >= ldexp(1.0, 62)) {
            assert_false(ok);
            continue;
        }
        assert_true(ok);
        assert_true(fabs((double)got - scaled) <= 0.5);
        if (fabs(scaled - trunc(scaled)) >= 0.5) { /* ties and above round away from zero */
            assert_true(fabs((double)got) > fabs(scaled));
        }
    }
}

static void from_f32_edges(void **state)
{
    (void)state;
    int64_t v;
    int32_t w;
    v = 77;
    assert_false(latq_from_f32(NAN, 10, &v));
    assert_true(v == 0); /* refused: *out = 0 */
    v = 77;
    assert_false(latq_from_f32(0x1p40f, 30, &v)); /* beyond 2^62 */
    assert_true(v == 0);
    assert_false(latq_from_f32(INFINITY, 0, &v));
    assert_false(latq_from_f32(-INFINITY, 0, &v));
    assert_true(latq_from_f32(FLT_TRUE_MIN, 62, &v) && v == 0); /* subnormal, far below lsb */
    assert_true(latq_from_f32(-0.0f, 20, &v) && v == 0);
    assert_true(latq_from_f32(0.5f, 0, &v) && v == 1);   /* tie away from zero */
    assert_true(latq_from_f32(-0.5f, 0, &v) && v == -1);
    assert_true(latq_from_f32(0x1.fffffep61f, 0, &v) && v == (int64_t)0xFFFFFF << 38);
    assert_false(latq_from_f32(0x1p62f, 0, &v));
    assert_true(latq_from_f32_i32(-2048.0f, 20, &w) && w == INT32_MIN);
    assert_false(latq_from_f32_i32(2048.0f, 20, &w));
    assert_int_equal(w, 0);
    assert_false(latq_from_f32_i32(nextafterf(-2048.0f, -INFINITY), 20, &w)); /* below INT32_MIN */
    assert_int_equal(w, 0);
    assert_true(latq_from_f32_i32(nextafterf(2048.0f, 0.0f), 20, &w) && w == INT32_MAX - 127);
}

/* BAM from rad: exact modulo a turn (double reference with fmod over a wide range) */
static void bam_from_rad_wraps_exactly(void **state)
{
    (void)state;
    test_rng_t rng = { 9 };
    for (int i = 0; i < 200000; i++) {
        const double rad = test_rng_uniform(&rng, -1.0, 1.0) *
                           ldexp(1.0, (int)test_rng_uniform(&rng, -5.0, 20.0));
        const int64_t rad_q29 = llround(ldexp(rad, 29));
        const double exact_turns = fmod(ldexp((double)rad_q29, -29) / (2.0 * M_PI), 1.0);
        const latq_bam_t got = latq_bam_from_rad_q29(rad_q29);
        const double want = exact_turns < 0 ? exact_turns + 1.0 : exact_turns;
        double err = (double)got / 4294967296.0 - want;
        err -= round(err); /* compare on the circle */
        /* the bound latq_fixed.h states: 0.5 unit of rounding plus |angle|/4 units (the Q30
         * constant 4/π), plus 0.5 for the double oracle */
        assert_true(fabs(err) * 4294967296.0 <= 1.0 + fabs(rad) / 4.0);
    }
    assert_int_equal(latq_bam_from_rad_q29(0), 0);
}

__extension__ typedef __int128 i128_t; /* GCC/Clang on x86-64: the exact oracle's width */
__extension__ typedef unsigned __int128 u128_t;

/* the conversion's arithmetic exactly as latq_fixed.h states it: round(rad_q29 · K / 2^30)
 * mod 2^32 with K = round(4/π · 2^30) (checked against 4/π here), in 128-bit integers */
static void bam_from_rad_is_the_rounded_product(void **state)
{
    (void)state;
    const int64_t k = 1367130551;
    assert_true(fabs((double)k - 4.0 / M_PI * 1073741824.0) <= 0.5);
    test_rng_t rng = { 10 };
    for (int i = 0; i < 100000; i++) {
        const int64_t rad_q29 = (int64_t)ldexp(test_rng_uniform(&rng, -1.0, 1.0),
                                               (int)test_rng_uniform(&rng, 0.0, 62.0));
        const i128_t p = (i128_t)rad_q29 * k + ((i128_t)1 << 29);
        const i128_t q = p >= 0 ? p >> 30 : -((-p + ((i128_t)1 << 30) - 1) >> 30); /* floor */
        const uint32_t want = (uint32_t)(u128_t)q;
        assert_int_equal(latq_bam_from_rad_q29(rad_q29), want);
    }
}

/* the written-out constants of latq_types.h are 1.0 in their formats */
static void unit_constants_are_powers_of_their_fracs(void **state)
{
    (void)state;
    assert_true(LATQ_ONE_Q24 == (int64_t)ldexp(1.0, LATQ_GAIN_FRAC));
    assert_true(LATQ_GAIN_FRAC == LATQ_DELTA_FRAC && LATQ_GAIN_FRAC == LATQ_RATE_FRAC);
    assert_true(LATQ_ONE_Q29 == (int64_t)ldexp(1.0, LATQ_RAD_FRAC));
    assert_true(LATQ_ONE_Q30 == (int64_t)ldexp(1.0, LATQ_UNIT_FRAC));
    assert_true(LATQ_POS_LIMIT == (int64_t)ldexp(16384.0, LATQ_POS_FRAC));
}

static void bam_to_rad_is_signed_half_open(void **state)
{
    (void)state;
    assert_int_equal(latq_bam_signed(0x80000000u), INT32_MIN);
    assert_int_equal(latq_bam_signed(0xFFFFFFFFu), -1);
    assert_int_equal(latq_bam_signed(0x7FFFFFFFu), INT32_MAX);
    assert_near(q_to_double(latq_bam_to_rad_q29(0x80000000u), LATQ_RAD_FRAC), -M_PI, 2e-9);
    assert_near(q_to_double(latq_bam_to_rad_q29(0x40000000u), LATQ_RAD_FRAC), M_PI / 2, 2e-9);
    assert_near(q_to_double(latq_bam_to_rad_q29(0xC0000000u), LATQ_RAD_FRAC), -M_PI / 2, 2e-9);
}

int run_fixed_tests(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(sat32_clamps_and_counts),
        cmocka_unit_test(mul_rounds_to_nearest),
        cmocka_unit_test(asr64_is_the_floor_of_the_quotient),
        cmocka_unit_test(narrow_handles_the_whole_int64_range),
        cmocka_unit_test(from_f32_is_exact_rounding),
        cmocka_unit_test(from_f32_edges),
        cmocka_unit_test(bam_from_rad_wraps_exactly),
        cmocka_unit_test(unit_constants_are_powers_of_their_fracs),
        cmocka_unit_test(bam_from_rad_is_the_rounded_product),
        cmocka_unit_test(bam_to_rad_is_signed_half_open),
    };
    return cmocka_run_group_tests_name("fixed", tests, NULL, NULL);
}
