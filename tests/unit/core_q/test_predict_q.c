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
    }
}

int run_predict_q_tests(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(a_car_on_a_circle_stays_on_it_q),
        cmocka_unit_test(a_prediction_beyond_the_position_limit_saturates),
    };
    return cmocka_run_group_tests_name("predict (Q)", tests, NULL, NULL);
}
