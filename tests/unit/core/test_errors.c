/* test_errors.c — the error state against geometry: offsets measured along the path normal,
 * rates as the world-frame velocity seen in the path frame, a concentric circle. */
#include "core_test.h"

#include "lat_errors.h"

/* World velocity of a body moving with (vx, vy) at heading φ, projected on the normal of θ. */
static double normal_speed(double theta, double phi, double vx, double vy)
{
    const double wx = vx * cos(phi) - vy * sin(phi), wy = vx * sin(phi) + vy * cos(phi);
    return -sin(theta) * wx + cos(theta) * wy;
}

static void offsets_in_a_rotated_path_frame(void **state)
{
    (void)state;
    const double theta = 2.5;
    const lat_traj_point_t ref = { 3.0f, -4.0f, (float)theta, 0.0f };
    /* 2 m ahead along the path and 0.7 m to its right */
    const double x = 3.0 + 2.0 * cos(theta) + 0.7 * sin(theta);
    const double y = -4.0 + 2.0 * sin(theta) - 0.7 * cos(theta);
    const double phi = theta + 0.3;
    lat_errors_t e;
    lat_errors_compute(&ref, (float)x, (float)y, (float)phi, 12.0f, -0.4f, 0.05f,
                       LAT_THETA_REF_SEED, &e);
    assert_near(e.e[LAT_E_D], -0.7, 2e-6);
    assert_near(e.e_s_m, 2.0, 2e-6);
    assert_near(e.e[LAT_E_PHI], 0.3, 1e-6);
    assert_near(e.e[LAT_E_D_DOT], normal_speed(theta, phi, 12.0, -0.4), 1e-5);
    assert_near(e.e[LAT_E_PHI_DOT], 0.05, 1e-7); /* κ = 0: ė_φ = φ̇ */
    assert_near(e.k_r_1_m, 0.0, 0.0);
    assert_int_equal(e.flags, 0);
}

/* A vehicle driving a circle concentric with the path, Δ inside it: e_d = Δ, and since it keeps
 * that distance and heading, ė_d = 0 and ė_φ = 0. */
static void concentric_circle_has_zero_rates(void **state)
{
    (void)state;
    const double r = 50.0, delta = 1.2, vx = 10.0;
    for (double alpha = -3.0; alpha < 3.1; alpha += 0.37) {
        const double cx = 0.0, cy = r;
        const lat_traj_point_t ref = { (float)(cx + r * sin(alpha)), (float)(cy - r * cos(alpha)),
                                       (float)alpha, (float)(1.0 / r) };
        const double x = cx + (r - delta) * sin(alpha), y = cy - (r - delta) * cos(alpha);
        lat_errors_t e;
        lat_errors_compute(&ref, (float)x, (float)y, (float)alpha, (float)vx, 0.0f,
                           (float)(vx / (r - delta)), LAT_THETA_REF_SEED, &e);
        assert_near(e.e[LAT_E_D], delta, 2e-5);
        assert_near(e.e_s_m, 0.0, 2e-5);
        assert_near(e.e[LAT_E_D_DOT], 0.0, 1e-5);
        assert_near(e.e[LAT_E_PHI], 0.0, 1e-6);
        assert_near(e.e[LAT_E_PHI_DOT], 0.0, 1e-6);
        assert_near(e.k_r_1_m, 1.0 / r, 1e-9);
    }
}

static void seed_and_apollo_heading_reference(void **state)
{
    (void)state;
    /* 1.5 m past the matched point on a κ = 0.02 path, heading that of the path 1.5 m on */
    const lat_traj_point_t ref = { 0.0f, 0.0f, 0.0f, 0.02f };
    lat_errors_t seed, apollo;
    lat_errors_compute(&ref, 1.5f, 0.0f, 0.03f, 10.0f, 0.0f, 0.2f, LAT_THETA_REF_SEED, &seed);
    lat_errors_compute(&ref, 1.5f, 0.0f, 0.03f, 10.0f, 0.0f, 0.2f, LAT_THETA_REF_APOLLO, &apollo);
    assert_near(seed.theta_ref_rad, 0.03, 1e-7);
    assert_near(seed.e[LAT_E_PHI], 0.0, 1e-7);
    assert_near(seed.e[LAT_E_D_DOT], 0.0, 1e-6);
    assert_near(apollo.theta_ref_rad, 0.0, 0.0);
    assert_near(apollo.e[LAT_E_PHI], 0.03, 1e-7);
    assert_near(apollo.e[LAT_E_D_DOT], 10.0 * sin(0.03), 1e-6);
    /* ė_φ = φ̇ − κ·ṡ with ṡ = vx·cos(e_φ) (e_d = 0) */
    assert_near(seed.e[LAT_E_PHI_DOT], 0.2 - 0.02 * 10.0, 1e-6);
    assert_near(apollo.e[LAT_E_PHI_DOT], 0.2 - 0.02 * 10.0 * cos(0.03), 1e-6);
}

static void heading_error_wraps(void **state)
{
    (void)state;
    const lat_traj_point_t ref = { 0.0f, 0.0f, -3.1f, 0.0f };
    lat_errors_t e;
    lat_errors_compute(&ref, 0.0f, 0.0f, 3.1f, 5.0f, 0.0f, 0.0f, LAT_THETA_REF_APOLLO, &e);
    assert_near(e.e[LAT_E_PHI], 6.2 - 2.0 * M_PI, 1e-6);
    assert_near(e.e[LAT_E_D_DOT], 5.0 * sin(6.2 - 2.0 * M_PI), 1e-5);
    lat_errors_compute(&ref, 0.0f, 0.0f, 40.0f, 5.0f, 0.0f, 0.0f, LAT_THETA_REF_APOLLO, &e);
    assert_near(e.e[LAT_E_PHI], 43.1 - 14.0 * M_PI, 1e-5);
}

static void curvature_guard_acts_and_flags(void **state)
{
    (void)state;
    /* κ = 0.5: the centre of curvature is 2 m to the left of the matched point */
    const lat_traj_point_t ref = { 0.0f, 0.0f, 0.0f, 0.5f };
    lat_errors_t e;
    lat_errors_compute(&ref, 0.0f, 1.0f, 0.0f, 4.0f, 0.0f, 0.0f, LAT_THETA_REF_APOLLO, &e);
    assert_int_equal(e.flags, 0); /* 1 − κ·e_d = 0.5 */
    assert_near(e.e[LAT_E_PHI_DOT], -0.5 * 4.0 / 0.5, 1e-6);
    const float beyond[] = { 1.9f, 2.0f, 3.0f }; /* 0.05, 0, −0.5 */
    for (unsigned i = 0; i < 3; i++) {
        lat_errors_compute(&ref, 0.0f, beyond[i], 0.0f, 4.0f, 0.0f, 0.0f, LAT_THETA_REF_APOLLO, &e);
        assert_int_equal(e.flags, LAT_FLAG_CURV_GUARD);
        assert_near(e.e[LAT_E_PHI_DOT], -0.5 * 4.0 / LAT_ERRORS_MIN_DENOM, 1e-5);
    }
}

/* φ̇_e = φ̇ − κ·ṡ with ṡ = (vx·cos e_φ − vy·sin e_φ)/(1 − κ·e_d): a lateral velocity and a
 * heading error on a curve, against the formula in double. */
static void path_rate_with_lateral_velocity(void **state)
{
    (void)state;
    const lat_traj_point_t ref = { 0.0f, 0.0f, 0.0f, 0.02f };
    const double ed = 0.8, eph = 0.2, vx = 12.0, vy = 1.5, w = 0.3;
    lat_errors_t e;
    lat_errors_compute(&ref, 0.0f, (float)ed, (float)eph, (float)vx, (float)vy, (float)w,
                       LAT_THETA_REF_APOLLO, &e);
    const double s_dot = (vx * cos(eph) - vy * sin(eph)) / (1.0 - 0.02 * ed);
    assert_near(e.e[LAT_E_PHI_DOT], w - 0.02 * s_dot, 1e-6);
    assert_near(e.e[LAT_E_D_DOT], vy * cos(eph) + vx * sin(eph), 1e-5);
}

int run_errors_tests(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(offsets_in_a_rotated_path_frame),
        cmocka_unit_test(concentric_circle_has_zero_rates),
        cmocka_unit_test(seed_and_apollo_heading_reference),
        cmocka_unit_test(heading_error_wraps),
        cmocka_unit_test(curvature_guard_acts_and_flags),
        cmocka_unit_test(path_rate_with_lateral_velocity),
    };
    return cmocka_run_group_tests_name("errors", tests, NULL, NULL);
}
