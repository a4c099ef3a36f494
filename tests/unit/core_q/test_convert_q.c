/* test_convert_q.c — the one-time conversions (vehicle, table, trajectory) accept what fits its
 * Q format and refuse what does not, each field on both sides of its limit. The oracle is the
 * format itself, in double: a value fits Q(frac) when round(x·2^frac) is an int32. */
#include <float.h>
#include <string.h>

#include "coreq_test.h"
#include "latq_table.h"
#include "latq_traj.h"
#include "latq_vehicle.h"

static bool fits_q(double x, unsigned frac)
{
    const double r = round(ldexp(x, (int)frac)); /* half away from zero, as latq_from_f32 */
    return isfinite(r) && r >= -2147483648.0 && r <= 2147483647.0;
}

/* the largest float below 2^31 / 2^frac, and that limit itself (a power of two) */
static float below_limit(unsigned frac) { return nextafterf(ldexpf(1.0f, 31 - (int)frac), 0.0f); }
static float at_limit(unsigned frac) { return ldexpf(1.0f, 31 - (int)frac); }

/* ---------------------------------------------------------------- vehicle */

typedef enum { F_STEER_RATE, F_PREVIEW, F_ENGAGE, F_B, F_A, F_CF, F_CR } vehicle_field_t;

static lat_vehicle_t sedan_with(vehicle_field_t f, float x)
{
    lat_vehicle_t v = test_sedan();
    switch (f) {
    case F_STEER_RATE: v.max_steer_rate_rad_s = x; break;
    case F_PREVIEW: v.preview_time_s = x; break;
    case F_ENGAGE: v.engage_speed_m_s = x; break;
    case F_B: v.b_m = x; break;
    case F_A: v.a_m = x; break;
    case F_CF: v.cf_n_rad = x; break;
    case F_CR: v.cr_n_rad = x; break;
    }
    return v;
}

/* the oracle: every stored quantity of latq_vehicle_t fits its format (double arithmetic) */
static bool vehicle_fits(const lat_vehicle_t *v)
{
    const double l = (double)v->a_m + v->b_m, mpl = v->m_kg / l;
    return fits_q(v->max_steer_rad, LATQ_ANGLE_FRAC) &&
           fits_q(v->max_steer_rate_rad_s, LATQ_RATE_FRAC) &&
           fits_q(v->preview_time_s, LATQ_TIME_FRAC) &&
           fits_q(v->engage_speed_m_s, LATQ_SPEED_FRAC) && fits_q(v->b_m, LATQ_LENGTH_FRAC) &&
           fits_q(l, LATQ_LENGTH_FRAC) && fits_q(mpl * (v->b_m / v->cf_n_rad), LATQ_US_FRAC) &&
           fits_q(mpl * (v->a_m / v->cr_n_rad), LATQ_US_FRAC);
}

static void assert_vehicle_init_as_the_format_says(const lat_vehicle_t *v)
{
    latq_vehicle_t q;
    memset(&q, 0x5A, sizeof q);
    const bool want = vehicle_fits(v);
    assert_int_equal(latq_vehicle_init(v, &q), want);
    if (want) {
        assert_int_equal(q.max_steer_rate_q24, (int32_t)llround(ldexp(v->max_steer_rate_rad_s, 24)));
        assert_int_equal(q.engage_speed_q20, (int32_t)llround(ldexp(v->engage_speed_m_s, 20)));
        assert_int_equal(q.b_q24, (int32_t)llround(ldexp(v->b_m, 24)));
    } else {
        assert_int_equal(q.max_steer_q24, 0); /* refused: out zeroed */
        assert_int_equal(q.wheelbase_q24, 0);
    }
}

static void vehicle_init_refuses_each_field_beyond_its_format(void **state)
{
    (void)state;
    const struct {
        vehicle_field_t f;
        unsigned frac;
    } limits[] = { { F_STEER_RATE, LATQ_RATE_FRAC }, { F_PREVIEW, LATQ_TIME_FRAC },
                   { F_ENGAGE, LATQ_SPEED_FRAC }, { F_B, LATQ_LENGTH_FRAC } };
    for (size_t i = 0; i < sizeof limits / sizeof limits[0]; i++) {
        const lat_vehicle_t inside = sedan_with(limits[i].f, below_limit(limits[i].frac) / 2.0f);
        const lat_vehicle_t beyond = sedan_with(limits[i].f, at_limit(limits[i].frac));
        assert_true(vehicle_fits(&inside));
        assert_false(vehicle_fits(&beyond));
        assert_vehicle_init_as_the_format_says(&inside);
        assert_vehicle_init_as_the_format_says(&beyond);
    }
    /* the speed limit exactly: 2048 m/s − 1 lsb fits, 2048 does not */
    const lat_vehicle_t fast = sedan_with(F_ENGAGE, below_limit(LATQ_SPEED_FRAC));
    assert_true(vehicle_fits(&fast));
    assert_vehicle_init_as_the_format_says(&fast);
    /* a + b beyond 128 m with b inside; the understeer terms with a soft axle (|c| = 1000 N/rad
     * makes m/L · b/c ≈ 0.9 s²/m, beyond Q34's ±0.125) */
    const lat_vehicle_t long_a = sedan_with(F_A, 127.0f);
    const lat_vehicle_t soft_front = sedan_with(F_CF, -1000.0f);
    const lat_vehicle_t soft_rear = sedan_with(F_CR, -1000.0f);
    const lat_vehicle_t softish_rear = sedan_with(F_CR, -20000.0f); /* 0.05 s²/m: fits */
    assert_false(vehicle_fits(&long_a));
    assert_false(vehicle_fits(&soft_front));
    assert_false(vehicle_fits(&soft_rear));
    assert_true(vehicle_fits(&softish_rear));
    assert_vehicle_init_as_the_format_says(&long_a);
    assert_vehicle_init_as_the_format_says(&soft_front);
    assert_vehicle_init_as_the_format_says(&soft_rear);
    assert_vehicle_init_as_the_format_says(&softish_rear);
}

/* a stored Q value against the double value it stands for, within `lsb` of its rounding */
static void assert_q_of(int32_t got, double want, unsigned frac, double lsb)
{
    assert_near(ldexp((double)got, -(int)frac), want, ldexp(0.5 + lsb, -(int)frac));
}

static void vehicle_init_stores_each_quantity_in_its_format(void **state)
{
    (void)state;
    /* the sedan and a long, heavy, soft-tyred, Apollo-referenced variant, against the same
     * quantities in double (the understeer terms are float32 products: 1e-6 relative, a few
     * Q34 lsb) */
    lat_vehicle_t v[2] = { test_sedan(), test_sedan() };
    v[1].a_m = 3.1f;
    v[1].b_m = 2.3f;
    v[1].m_kg = 4200.0f;
    v[1].cf_n_rad = -90000.0f;
    v[1].cr_n_rad = -150000.0f;
    v[1].preview_time_s = 0.35f;
    v[1].max_steer_rate_rad_s = 0.9f;
    v[1].theta_ref = LAT_THETA_REF_APOLLO;
    for (size_t i = 0; i < 2; i++) {
        latq_vehicle_t q;
        assert_true(latq_vehicle_init(&v[i], &q));
        const double l = (double)v[i].a_m + v[i].b_m, mpl = v[i].m_kg / l;
        const double us_b = mpl * v[i].b_m / v[i].cf_n_rad, us_a = mpl * v[i].a_m / v[i].cr_n_rad;
        assert_q_of(q.max_steer_q24, v[i].max_steer_rad, LATQ_DELTA_FRAC, 0.0);
        assert_q_of(q.max_steer_rate_q24, v[i].max_steer_rate_rad_s, LATQ_RATE_FRAC, 0.0);
        assert_q_of(q.preview_time_q24, v[i].preview_time_s, LATQ_TIME_FRAC, 0.0);
        assert_q_of(q.engage_speed_q20, v[i].engage_speed_m_s, LATQ_SPEED_FRAC, 0.0);
        assert_q_of(q.b_q24, v[i].b_m, LATQ_LENGTH_FRAC, 0.0);
        /* a + b is a float sum: half an ulp of it is at most 2^-24·l, l Q24 lsb */
        assert_q_of(q.wheelbase_q24, l, LATQ_LENGTH_FRAC, l);
        assert_q_of(q.us_b_cf_q34, us_b, LATQ_US_FRAC, 1e-6 * fabs(ldexp(us_b, LATQ_US_FRAC)));
        assert_q_of(q.us_a_cr_q34, us_a, LATQ_US_FRAC, 1e-6 * fabs(ldexp(us_a, LATQ_US_FRAC)));
        assert_int_equal(q.theta_ref, v[i].theta_ref);
    }
}

static void vehicle_init_bounds_max_steer_by_the_q28_command(void **state)
{
    (void)state;
    latq_vehicle_t q;
    lat_vehicle_t v = test_sedan();
    /* the Q28 command history holds |δ| < 8 rad: max_steer must stay below it */
    v.max_steer_rad = below_limit(LATQ_ANGLE_FRAC);
    assert_true(latq_vehicle_init(&v, &q));
    assert_int_equal(q.max_steer_q24, (int32_t)llround(ldexp(v.max_steer_rad, 24)));
    v.max_steer_rad = at_limit(LATQ_ANGLE_FRAC);
    assert_false(latq_vehicle_init(&v, &q));
    v.max_steer_rad = at_limit(LATQ_DELTA_FRAC); /* not even Q24 */
    assert_false(latq_vehicle_init(&v, &q));
}

static void vehicle_init_stores_the_feedback_clamp_or_none(void **state)
{
    (void)state;
    latq_vehicle_t q;
    lat_vehicle_t v = test_sedan();
    const float none[] = { 0.0f, -0.3f, NAN, INFINITY };
    for (size_t i = 0; i < sizeof none / sizeof none[0]; i++) {
        v.max_feedback_lat_error_m = none[i]; /* no clamp: stored as 0 (refused by a
                                                  dare-actuator table at run time) */
        assert_true(latq_vehicle_init(&v, &q));
        assert_int_equal(q.max_fb_lat_error_q16, 0);
    }
    v.max_feedback_lat_error_m = 0.3f;
    assert_true(latq_vehicle_init(&v, &q));
    assert_int_equal(q.max_fb_lat_error_q16, (int32_t)llround(ldexp(0.3f, 16)));
    v.max_feedback_lat_error_m = ldexpf(1.0f, -16); /* the smallest clamp: one lsb */
    assert_true(latq_vehicle_init(&v, &q));
    assert_int_equal(q.max_fb_lat_error_q16, 1);
    v.max_feedback_lat_error_m = at_limit(LATQ_POS_FRAC); /* 32 768 m: beyond Q16 */
    assert_false(latq_vehicle_init(&v, &q));
    v.max_feedback_lat_error_m = 1e-6f; /* positive, but 0 in Q16: a clamp of nothing */
    assert_true(fits_q(1e-6, LATQ_POS_FRAC) && llround(ldexp(1e-6, 16)) == 0);
    assert_false(latq_vehicle_init(&v, &q));
}

/* ---------------------------------------------------------------- table */

static double lin_gain(double v, unsigned i) { return 0.1 * (i + 1) + 0.01 * v; }

static const test_segment_t SEG[] = { { 0.5, 0.5, 20 } };

typedef struct {
    uint32_t words[2048];
    lat_table_t t;
    int32_t gains[64 * LAT_MAX_GAINS];
} aug_table_t;

static void open_dare_actuator(aug_table_t *a)
{
    const size_t len = test_table_build_method(a->words, sizeof a->words, SEG, 1,
                                               LAT_METHOD_DARE_ACTUATOR, 0.03, lin_gain);
    assert_int_equal(lat_table_open(&a->t, a->words, len), LAT_TABLE_OK);
}

static void assert_table_refused(const lat_table_t *t, int32_t *gains)
{
    latq_table_t q;
    memset(&q, 0x5A, sizeof q);
    assert_false(latq_table_init(t, gains, 64 * LAT_MAX_GAINS, &q));
    assert_int_equal(q.n_rows, 0);
}

static void table_init_converts_the_actuator_model(void **state)
{
    (void)state;
    static aug_table_t a;
    open_dare_actuator(&a);
    latq_table_t q;
    assert_true(latq_table_init(&a.t, a.gains, 64 * LAT_MAX_GAINS, &q));
    assert_int_equal(q.n_delay, a.t.n_delay);
    assert_int_equal(q.act_m, a.t.act_m);
    assert_int_equal(q.act_phi_q30, (int32_t)llround(ldexp(a.t.act_phi, 30)));
    assert_int_equal(q.act_g0_q30, (int32_t)llround(ldexp(a.t.act_g0, 30)));
    assert_int_equal(q.act_g1_q30, (int32_t)llround(ldexp(a.t.act_g1, 30)));
    const double latency = (double)a.t.params.actuator_delay_s + a.t.params.actuator_lag_s;
    assert_true(fabs(q_to_double(q.latency_q24, LATQ_TIME_FRAC) - latency) <= ldexp(1.0, -24));
    for (uint32_t i = 0; i < a.t.n_rows * a.t.n_gains; i++) {
        assert_int_equal(a.gains[i], (int32_t)llround(ldexp(a.t.rows[i], 24)));
    }
}

static void table_init_refuses_what_does_not_fit_its_format(void **state)
{
    (void)state;
    static aug_table_t a;
    open_dare_actuator(&a);
    lat_table_t t;
    assert_false(latq_table_init(NULL, a.gains, 64 * LAT_MAX_GAINS, &(latq_table_t){ 0 }));
    t = a.t;
    t.n_gains = LAT_MAX_GAINS + 1u;
    assert_table_refused(&t, a.gains);
    t = a.t;
    t.v_min_m_s = -at_limit(LATQ_SPEED_FRAC) * 2.0f;
    assert_table_refused(&t, a.gains);
    t = a.t;
    t.v_max_m_s = at_limit(LATQ_SPEED_FRAC);
    assert_table_refused(&t, a.gains);
    t = a.t;
    t.n_delay = LAT_MAX_DELAY_STATES + 1u;
    assert_table_refused(&t, a.gains);
    t = a.t;
    t.act_m = LAT_MAX_DELAY_STATES + 1u;
    assert_table_refused(&t, a.gains);
    /* the model coefficients are Q30: |x| < 2 */
    float *coef[] = { &t.act_phi, &t.act_g0, &t.act_g1 };
    for (size_t i = 0; i < 3; i++) {
        t = a.t;
        *coef[i] = at_limit(LATQ_UNIT_FRAC);
        assert_table_refused(&t, a.gains);
        t = a.t;
        *coef[i] = -below_limit(LATQ_UNIT_FRAC);
        latq_table_t q;
        assert_true(latq_table_init(&t, a.gains, 64 * LAT_MAX_GAINS, &q));
    }
    t = a.t;
    t.params.actuator_delay_s = at_limit(LATQ_TIME_FRAC);
    assert_table_refused(&t, a.gains);
    t = a.t;
    t.params.actuator_lag_s = at_limit(LATQ_TIME_FRAC);
    assert_table_refused(&t, a.gains);
    /* each fits Q24 (< 128 s), their sum, the latency, does not */
    t = a.t;
    t.params.actuator_delay_s = 100.0f;
    t.params.actuator_lag_s = 100.0f;
    assert_table_refused(&t, a.gains);
    t.params.actuator_lag_s = 27.0f; /* 127 s: fits */
    latq_table_t q;
    assert_true(latq_table_init(&t, a.gains, 64 * LAT_MAX_GAINS, &q));
    assert_int_equal(q.latency_q24, 127 << 24);
}

static void table_init_refuses_segments_that_do_not_fit(void **state)
{
    (void)state;
    static aug_table_t a;
    open_dare_actuator(&a);
    lat_table_t t = a.t;
    t.segments[0].v0_m_s = at_limit(LATQ_SPEED_FRAC);
    assert_table_refused(&t, a.gains);
    t = a.t;
    t.segments[0].dv_m_s = at_limit(LATQ_SPEED_FRAC);
    assert_table_refused(&t, a.gains);
    t = a.t;
    t.segments[0].dv_m_s = 1e-7f; /* > 0, but 0 in Q20: no grid */
    assert_table_refused(&t, a.gains);
    t = a.t;
    t.segments[0].dv_m_s = ldexpf(1.0f, -20); /* one lsb: a grid */
    latq_table_t q;
    assert_true(latq_table_init(&t, a.gains, 64 * LAT_MAX_GAINS, &q));
    assert_int_equal(q.segments[0].dv_q20, 1);
}

/* ---------------------------------------------------------------- trajectory */

static void traj_init_refuses_points_beyond_the_position_limit(void **state)
{
    (void)state;
    /* ±16 384 m (LATQ_POS_LIMIT) keeps every difference of two positions an int32 */
    const float lim = 16384.0f, in = nextafterf(16384.0f, 0.0f);
    const float xs[] = { lim, -lim, in, -in };
    const bool ok[] = { false, false, true, true };
    for (size_t k = 0; k < 4; k++) {
        for (int axis = 0; axis < 2; axis++) {
            lat_traj_point_t p[3] = { { 0, 0, 0, 0 }, { 1, 0, 0, 0 }, { 2, 0, 0, 0 } };
            if (axis == 0) {
                p[1].x_m = xs[k];
            } else {
                p[1].y_m = xs[k];
            }
            latq_traj_point_t q[3];
            latq_traj_t t;
            const lat_traj_t ft = { p, 3, 0, 0, 1 };
            uint32_t bad = 99;
            assert_int_equal(latq_traj_init(&ft, q, 3, &t, &bad),
                             ok[k] ? LATQ_TRAJ_OK : LATQ_TRAJ_ERR_RANGE);
            assert_int_equal(bad, ok[k] ? 0 : 1);
        }
    }
}

static void traj_init_refuses_a_bad_heading_and_a_path_too_long(void **state)
{
    (void)state;
    lat_traj_point_t p[4] = { { 0, 0, 0, 0 }, { 1, 0, NAN, 0 }, { 2, 0, 0, 0 }, { 3, 0, 0, 0 } };
    latq_traj_point_t q[4];
    latq_traj_t t;
    lat_traj_t ft = { p, 4, 0, 0, 1 };
    uint32_t bad = 99;
    assert_int_equal(latq_traj_init(&ft, q, 4, &t, &bad), LATQ_TRAJ_ERR_RANGE);
    assert_int_equal(bad, 1);
    p[1].theta_rad = INFINITY;
    assert_int_equal(latq_traj_init(&ft, q, 4, &t, NULL), LATQ_TRAJ_ERR_RANGE); /* no index */
    /* s is a uint32 Q16: at most 65 536 m. Three chords of 30 000 m: point 3 ends too far */
    const lat_traj_point_t zig[4] = { { -15000, 0, 0, 0 }, { 15000, 0, 0, 0 },
                                      { -15000, 0, 0, 0 }, { 15000, 0, 0, 0 } };
    ft.points = zig;
    assert_int_equal(latq_traj_init(&ft, q, 4, &t, &bad), LATQ_TRAJ_ERR_RANGE);
    assert_int_equal(bad, 3);
    assert_int_equal(t.count, 0);
    ft.count = 3; /* 60 000 m: fits */
    assert_int_equal(latq_traj_init(&ft, q, 4, &t, &bad), LATQ_TRAJ_OK);
    assert_int_equal(q[2].s_q16, 60000u << 16);
    ft.points = NULL;
    assert_int_equal(latq_traj_init(&ft, q, 4, &t, &bad), LATQ_TRAJ_ERR_EMPTY);
    assert_int_equal(latq_traj_init(NULL, q, 4, &t, &bad), LATQ_TRAJ_ERR_EMPTY);
}

/* a 2-point trajectory from (x0, y0) to (x1, y1) in Q16 lsbs, each an exact float; returns the
 * converted s of point 1, the one chord */
static uint32_t chord_lsb(int64_t x0, int64_t y0, int64_t x1, int64_t y1)
{
    const lat_traj_point_t p[2] = { { ldexpf((float)x0, -16), ldexpf((float)y0, -16), 0, 0 },
                                    { ldexpf((float)x1, -16), ldexpf((float)y1, -16), 0, 0 } };
    latq_traj_point_t q[2];
    latq_traj_t t;
    const lat_traj_t ft = { p, 2, 0, 0, 1 };
    assert_int_equal(latq_traj_init(&ft, q, 2, &t, NULL), LATQ_TRAJ_OK); /* two points suffice */
    assert_int_equal(t.count, 2);
    assert_int_equal(q[0].s_q16, 0);
    return q[1].s_q16;
}

static void traj_init_s_is_each_chord_rounded_to_the_nearest_lsb(void **state)
{
    (void)state;
    /* hand-derived: a repeated point, √2 = 1.41, √20 = 4.47 (20 = 4² + 4: the largest n that
     * rounds down to 4), √8 = 2.83, √13 = 3.61, 3-4-5, powers of 4, and the longest chord:
     * √2 · (2^31 − 128) = 3 037 000 318.96 */
    assert_int_equal(chord_lsb(5, 7, 5, 7), 0);
    assert_int_equal(chord_lsb(0, 0, 1, 1), 1);
    assert_int_equal(chord_lsb(0, 0, 4, 2), 4);
    assert_int_equal(chord_lsb(0, 0, 2, 2), 3);
    assert_int_equal(chord_lsb(1, 1, -1, 4), 4);
    assert_int_equal(chord_lsb(0, 0, 3, -4), 5);
    assert_int_equal(chord_lsb(0, 0, 2, 0), 2);
    assert_int_equal(chord_lsb(0, 0, 0, 1), 1);
    assert_int_equal(chord_lsb(-(1 << 29), 0, 1 << 29, 0), 1u << 30);
    const int64_t edge = ((int64_t)1 << 30) - 64; /* inside the limit, 24 significant bits */
    assert_int_equal(chord_lsb(-edge, -edge, edge, edge), 3037000319u);
    /* the double oracle: within ½ lsb of √(dx² + dy²) (double's own error here is below 1e-6
     * lsb), for random points of every magnitude up to the position limit */
    test_rng_t rng = { 61 };
    for (int k = 0; k < 3000; k++) {
        const int bits = 1 + k % 30;
        const double step = ldexp(1.0, bits > 24 ? bits - 24 : 0); /* keeps each float exact */
        const double span = ldexp(1.0, bits) - step;
        int64_t c[4];
        for (int i = 0; i < 4; i++) {
            c[i] = (int64_t)(round(test_rng_uniform(&rng, -span, span) / step) * step);
        }
        const double dx = (double)(c[2] - c[0]), dy = (double)(c[3] - c[1]);
        const double exact = sqrt(dx * dx + dy * dy);
        const uint32_t got = chord_lsb(c[0], c[1], c[2], c[3]);
        if (!(fabs((double)got - exact) <= 0.5 + 1e-6)) {
            fail_msg("chord (%lld, %lld) to (%lld, %lld): %u lsb, sqrt %.6f", (long long)c[0],
                     (long long)c[1], (long long)c[2], (long long)c[3], got, exact);
        }
    }
}

static void traj_init_takes_a_path_one_lsb_short_of_the_s_limit(void **state)
{
    (void)state;
    /* chords X, 2X, X + f along x with X = 2^30 − 2^12 lsb (16 383.9375 m) and f = 2^14 − 1
     * lsb: s = 2^32 − 1, the largest uint32 Q16; with f one lsb more it is refused at point 3 */
    lat_traj_point_t p[4] = { { 0, 0, 0, 0 }, { 16383.9375f, 0, 0, 0 }, { -16383.9375f, 0, 0, 0 },
                              { ldexpf(16383.0f, -16), 0, 0, 0 } };
    latq_traj_point_t q[4];
    latq_traj_t t;
    const lat_traj_t ft = { p, 4, 0, 0, 1 };
    uint32_t bad = 99;
    assert_int_equal(latq_traj_init(&ft, q, 4, &t, &bad), LATQ_TRAJ_OK);
    assert_int_equal(q[3].s_q16, UINT32_MAX);
    assert_int_equal(t.count, 4);
    assert_ptr_equal(t.points, q);
    p[3].x_m = ldexpf(16384.0f, -16);
    assert_int_equal(latq_traj_init(&ft, q, 4, &t, &bad), LATQ_TRAJ_ERR_RANGE);
    assert_int_equal(bad, 3);
    /* a refused trajectory leaves *out all zero, not the view of the buffer */
    assert_null(t.points);
    assert_int_equal(t.count, 0);
}

int run_convert_q_tests(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(vehicle_init_refuses_each_field_beyond_its_format),
        cmocka_unit_test(vehicle_init_stores_each_quantity_in_its_format),
        cmocka_unit_test(vehicle_init_bounds_max_steer_by_the_q28_command),
        cmocka_unit_test(vehicle_init_stores_the_feedback_clamp_or_none),
        cmocka_unit_test(table_init_converts_the_actuator_model),
        cmocka_unit_test(table_init_refuses_what_does_not_fit_its_format),
        cmocka_unit_test(table_init_refuses_segments_that_do_not_fit),
        cmocka_unit_test(traj_init_refuses_points_beyond_the_position_limit),
        cmocka_unit_test(traj_init_refuses_a_bad_heading_and_a_path_too_long),
        cmocka_unit_test(traj_init_s_is_each_chord_rounded_to_the_nearest_lsb),
        cmocka_unit_test(traj_init_takes_a_path_one_lsb_short_of_the_s_limit),
    };
    return cmocka_run_group_tests_name("convert_q", tests, NULL, NULL);
}
