/* test_errors_q.c — latq_errors_compute against the error equations in double, on random
 * references and poses, tight curves included (where 1 − κ·e_d falls below the guard). */
#include "coreq_test.h"

#include "lat_errors.h"
#include "latq_errors.h"
#include "latq_fixed.h"

static int32_t q_of(double v, unsigned frac) { return (int32_t)llround(ldexp(v, (int)frac)); }

static void errors_match_the_equations_and_guard_tight_curves(void **state)
{
    (void)state;
    test_rng_t rng = { 77 };
    unsigned guarded = 0, free_ = 0;
    for (int n = 0; n < 50000; n++) {
        const lat_theta_ref_t mode = n % 2 == 0 ? LAT_THETA_REF_SEED : LAT_THETA_REF_APOLLO;
        const uint32_t theta = (uint32_t)test_rng_uniform(&rng, 0.0, 4294967295.0);
        const uint32_t phi = theta + (uint32_t)(int32_t)test_rng_uniform(&rng, -3e8, 3e8);
        const latq_traj_point_t ref = { q_of(test_rng_uniform(&rng, -500, 500), LATQ_POS_FRAC),
                                        q_of(test_rng_uniform(&rng, -500, 500), LATQ_POS_FRAC),
                                        theta, q_of(test_rng_uniform(&rng, -1.0, 1.0), 28), 0 };
        const int32_t x = ref.x_q16 + q_of(test_rng_uniform(&rng, -3, 3), LATQ_POS_FRAC);
        const int32_t y = ref.y_q16 + q_of(test_rng_uniform(&rng, -3, 3), LATQ_POS_FRAC);
        /* ≤ 12 m/s: with the guard s_dot ≤ 10·v, and κ·s_dot must fit Q24 rad/s (< 128) */
        const int32_t vx = q_of(test_rng_uniform(&rng, 0.0, 12.0), LATQ_SPEED_FRAC);
        const int32_t vy = q_of(test_rng_uniform(&rng, -2.0, 2.0), LATQ_SPEED_FRAC);
        const int32_t r = q_of(test_rng_uniform(&rng, -1.0, 1.0), LATQ_RATE_FRAC);
        latq_errors_t e;
        uint32_t sat = 0;
        latq_errors_compute(&ref, x, y, phi, vx, vy, r, mode, &e, &sat);
        /* the oracle, in double from the same Q inputs */
        const double th = (double)latq_bam_signed(theta) * M_PI / 2147483648.0;
        const double ph = (double)latq_bam_signed(phi) * M_PI / 2147483648.0;
        const double k = q_to_double(ref.kappa_q28, 28);
        const double dx = q_to_double(x - ref.x_q16, 16), dy = q_to_double(y - ref.y_q16, 16);
        const double e_d = -sin(th) * dx + cos(th) * dy, e_s = cos(th) * dx + sin(th) * dy;
        assert_int_equal(sat, 0);
        assert_near(q_to_double(e.e_d_q16, 16), e_d, 3e-5);
        assert_near(q_to_double(e.e_s_q16, 16), e_s, 3e-5);
        /* downstream the module works from its Q16 e_d and e_s (checked just above): the
         * oracle does too, so the rest is compared at the precision of the Q30 products */
        const double e_dq = q_to_double(e.e_d_q16, 16), e_sq = q_to_double(e.e_s_q16, 16);
        const double th_r = mode == LAT_THETA_REF_APOLLO ? th : th + k * e_sq;
        const double h = remainder(ph - th_r, 2.0 * M_PI);
        const double vxd = q_to_double(vx, 20), vyd = q_to_double(vy, 20);
        const double denom = 1.0 - k * e_dq, min_denom = (double)LAT_ERRORS_MIN_DENOM;
        if (fabs(denom - min_denom) < 1e-6) {
            continue; /* on the guard's edge either answer is right */
        }
        const bool guard = denom < min_denom;
        const double s_dot = (vxd * cos(h) - vyd * sin(h)) / (guard ? min_denom : denom);
        assert_int_equal(e.flags, guard ? LAT_FLAG_CURV_GUARD : 0u);
        guarded += guard;
        free_ += !guard;
        assert_near(q_to_double(e.e_phi_q29, 29), h, 1e-8);
        assert_near(q_to_double(e.e_d_dot_q20, 20), vyd * cos(h) + vxd * sin(h), 1e-6);
        assert_near(q_to_double(e.e_phi_dot_q24, 24), q_to_double(r, 24) - k * s_dot,
                    1e-6 + 1e-6 * fabs(k * s_dot));
    }
    assert_true(guarded > 1000 && free_ > 1000); /* both sides of the guard were driven */
}

static void the_guard_is_the_float_cores(void **state)
{
    (void)state;
    assert_true(LATQ_ERRORS_MIN_DENOM_Q30 == llround(ldexp(LAT_ERRORS_MIN_DENOM, LATQ_UNIT_FRAC)));
    /* 1 − κ·e_d exactly at the guard is not guarded: κ_q28 · e_d_q16 / 2^14 = 2^30 − guard with
     * e_d = 0.25 m (2^14 in Q16, θ = 0: e_d is dy) and κ_q28 = 2^30 − guard */
    const int32_t kappa = LATQ_ONE_Q30 - LATQ_ERRORS_MIN_DENOM_Q30;
    const latq_traj_point_t ref = { 0, 0, 0, kappa, 0 };
    latq_errors_t e;
    uint32_t sat = 0;
    latq_errors_compute(&ref, 0, 16384, 0, 1 << 20, 0, 0, LAT_THETA_REF_APOLLO, &e, &sat);
    assert_int_equal(e.e_d_q16, 16384);
    assert_int_equal(e.flags, 0);
    latq_errors_compute(&ref, 0, 16385, 0, 1 << 20, 0, 0, LAT_THETA_REF_APOLLO, &e, &sat);
    assert_int_equal(e.flags, LAT_FLAG_CURV_GUARD); /* one lsb further: guarded */
}

int run_errors_q_tests(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(errors_match_the_equations_and_guard_tight_curves),
        cmocka_unit_test(the_guard_is_the_float_cores),
    };
    return cmocka_run_group_tests_name("errors_q", tests, NULL, NULL);
}
