/* test_predict_q.c — the fixed-point arc prediction: a car on a circle stays on it, and the
 * pose matches the closed form in double, on both sides of the sinc series threshold. */
#include "coreq_test.h"

#include "latq_fixed.h"
#include "latq_predict.h"

static int32_t q_of(double v, unsigned frac) { return (int32_t)llround(ldexp(v, (int)frac)); }

static void a_car_on_a_circle_stays_on_it_q(void **state)
{
    (void)state;
    test_rng_t rng = { 4243 };
    for (int n = 0; n < 20000; n++) {
        const double radius = test_rng_uniform(&rng, 10.0, 2000.0);
        const double side = n % 2 == 0 ? 1.0 : -1.0;
        const double vx = test_rng_uniform(&rng, 1.0, 40.0), vy = test_rng_uniform(&rng, -1.0, 1.0);
        /* the inputs as the Q core holds them, and the circle they define exactly */
        const int32_t vx_q = q_of(vx, LATQ_SPEED_FRAC), vy_q = q_of(vy, LATQ_SPEED_FRAC);
        const double vxd = q_to_double(vx_q, LATQ_SPEED_FRAC), vyd = q_to_double(vy_q, LATQ_SPEED_FRAC);
        const int32_t w_q = q_of(side * hypot(vxd, vyd) / radius, LATQ_RATE_FRAC);
        const double w = q_to_double(w_q, LATQ_RATE_FRAC), r_exact = hypot(vxd, vyd) / fabs(w);
        const uint32_t phi_bam = (uint32_t)(test_rng_uniform(&rng, 0.0, 4294967295.0));
        const double phi = (double)latq_bam_signed(phi_bam) * M_PI / 2147483648.0;
        const double gamma = phi + atan2(vyd, vxd);
        const double cx = 100.0 - copysign(r_exact, w) * sin(gamma);
        const double cy = -50.0 + copysign(r_exact, w) * cos(gamma);
        const int32_t t_q = q_of(test_rng_uniform(&rng, 0.0, 1.0), LATQ_TIME_FRAC);
        const latq_pose_t p = { q_of(100.0, LATQ_POS_FRAC), q_of(-50.0, LATQ_POS_FRAC), phi_bam };
        uint32_t sat = 0;
        const latq_pose_t q = latq_predict_pose(p, vx_q, vy_q, w_q, t_q, &sat);
        assert_int_equal(sat, 0);
        const double x = q_to_double(q.x_q16, LATQ_POS_FRAC), y = q_to_double(q.y_q16, LATQ_POS_FRAC);
        /* Q16 positions (7.6 µm rounding), a sinc accurate to 4e-8 relative over ≤ 40 m */
        assert_near(hypot(x - cx, y - cy), r_exact, 2e-5 + 2e-6 * hypot(vxd, vyd));
        /* and at the arc's end, turned w·t around the centre (not merely somewhere on it) */
        const double end = gamma + w * q_to_double(t_q, LATQ_TIME_FRAC);
        assert_near(x, cx + copysign(r_exact, w) * sin(end), 2e-5 + 2e-6 * hypot(vxd, vyd));
        assert_near(y, cy - copysign(r_exact, w) * cos(end), 2e-5 + 2e-6 * hypot(vxd, vyd));
        const double turn = w * q_to_double(t_q, LATQ_TIME_FRAC);
        const double heading = (double)latq_bam_signed(q.phi - phi_bam) * M_PI / 2147483648.0;
        assert_near(heading, remainder(turn, 2.0 * M_PI), 5e-9);
    }
}

/* a prediction that would leave ±LATQ_POS_LIMIT (16 384 m) stops one lsb inside it, counted */
static void a_prediction_beyond_the_position_limit_saturates(void **state)
{
    (void)state;
    const int32_t edge = LATQ_POS_LIMIT - q_of(10.0, LATQ_POS_FRAC); /* 10 m inside */
    const int32_t t = q_of(1.0, LATQ_TIME_FRAC), v = q_of(20.0, LATQ_SPEED_FRAC);
    const latq_bam_t east = 0, north = 0x40000000u, west = 0x80000000u, south = 0xC0000000u;
    const struct {
        latq_pose_t p;
        int dir_x, dir_y; /* the unit direction of travel */
    } cases[] = {
        { { edge, 0, east }, 1, 0 },
        { { -edge, 0, west }, -1, 0 },
        { { 0, edge, north }, 0, 1 },
        { { 0, -edge, south }, 0, -1 },
    };
    const int32_t five_m = q_of(5.0, LATQ_POS_FRAC);
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        const int dx = cases[i].dir_x, dy = cases[i].dir_y;
        /* 20 m/s for 1 s would end 10 m beyond the limit */
        uint32_t sat = 0;
        const latq_pose_t q = latq_predict_pose(cases[i].p, v, 0, 0, t, &sat);
        assert_int_equal(sat, 1);
        assert_int_equal(q.x_q16, dx == 0 ? 0 : dx * (LATQ_POS_LIMIT - 1));
        assert_int_equal(q.y_q16, dy == 0 ? 0 : dy * (LATQ_POS_LIMIT - 1));
        /* 5 m/s for 1 s ends 5 m inside: exact, no saturation */
        sat = 0;
        const latq_pose_t r = latq_predict_pose(cases[i].p, v / 4, 0, 0, t, &sat);
        assert_int_equal(sat, 0);
        assert_int_equal(r.x_q16, cases[i].p.x_q16 + dx * five_m);
        assert_int_equal(r.y_q16, cases[i].p.y_q16 + dy * five_m);
        /* 10 m/s for 1 s ends exactly on the limit, which is outside: one lsb inside, counted */
        sat = 0;
        const latq_pose_t on = latq_predict_pose(cases[i].p, v / 2, 0, 0, t, &sat);
        assert_int_equal(sat, 1);
        assert_int_equal(on.x_q16, dx * (LATQ_POS_LIMIT - 1));
        assert_int_equal(on.y_q16, dy * (LATQ_POS_LIMIT - 1));
    }
}

/* t ≤ 0 returns the pose as given, even one outside the limit; the shortest t > 0 (one lsb,
 * 6e-8 s) already moves a fast car: v·t against double */
static void a_horizon_of_zero_predicts_nothing_and_one_lsb_moves(void **state)
{
    (void)state;
    const latq_pose_t outside = { LATQ_POS_LIMIT + 100, -LATQ_POS_LIMIT - 7, 0x12345678u };
    const int32_t v = q_of(1000.0, LATQ_SPEED_FRAC), w = q_of(0.5, LATQ_RATE_FRAC);
    const int32_t ts[] = { 0, -1, INT32_MIN };
    for (size_t i = 0; i < sizeof ts / sizeof ts[0]; i++) {
        uint32_t sat = 0;
        const latq_pose_t q = latq_predict_pose(outside, v, v, w, ts[i], &sat);
        assert_int_equal(q.x_q16, outside.x_q16);
        assert_int_equal(q.y_q16, outside.y_q16);
        assert_int_equal(q.phi, outside.phi);
        assert_int_equal(sat, 0);
    }
    uint32_t sat = 0;
    const latq_pose_t from = { 0, 0, 0 };
    const latq_pose_t q = latq_predict_pose(from, v, 0, 0, 1, &sat);
    assert_near(q_to_double(q.x_q16, LATQ_POS_FRAC), 1000.0 * ldexp(1.0, -LATQ_TIME_FRAC),
                ldexp(1.0, -LATQ_POS_FRAC));
    assert_true(q.x_q16 > 0);
    assert_int_equal(q.y_q16, 0);
}

/* at 1000 m/s for 1 s a sinc error of 1e-7 (the series' h⁴ term at 0.049 rad) is 96 µm: the
 * series branch (|h| < 0.05 rad) against the closed form in double, either turn direction */
static void the_series_branch_is_exact_at_speed(void **state)
{
    (void)state;
    const int32_t t = q_of(1.0, LATQ_TIME_FRAC), v = q_of(1000.0, LATQ_SPEED_FRAC);
    const double hs[] = { 0.049, -0.049, 0.03, -0.012, 0.0 };
    for (size_t i = 0; i < sizeof hs / sizeof hs[0]; i++) {
        const int32_t w_q = q_of(2.0 * hs[i], LATQ_RATE_FRAC);
        const double h = q_to_double(w_q, LATQ_RATE_FRAC) / 2.0;
        const double sinc = fabs(h) > 0.0 ? sin(h) / h : 1.0;
        uint32_t sat = 0;
        const latq_pose_t p = { 0, 0, 0 };
        const latq_pose_t q = latq_predict_pose(p, v, 0, w_q, t, &sat);
        assert_int_equal(sat, 0);
        /* the chord t·sinc is Q24 s: half its lsb at 1000 m/s is 30 µm; the rest is µm */
        const double tol = 1000.0 * ldexp(1.0, -LATQ_TIME_FRAC - 1) + 5e-6;
        assert_near(q_to_double(q.x_q16, LATQ_POS_FRAC), 1000.0 * sinc * cos(h), tol);
        assert_near(q_to_double(q.y_q16, LATQ_POS_FRAC), 1000.0 * sinc * sin(h), tol);
    }
}

int run_predict_q_tests(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(a_car_on_a_circle_stays_on_it_q),
        cmocka_unit_test(a_prediction_beyond_the_position_limit_saturates),
        cmocka_unit_test(a_horizon_of_zero_predicts_nothing_and_one_lsb_moves),
        cmocka_unit_test(the_series_branch_is_exact_at_speed),
    };
    return cmocka_run_group_tests_name("predict (Q)", tests, NULL, NULL);
}
