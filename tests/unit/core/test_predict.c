/* test_predict.c — the constant-yaw-rate (arc) prediction step. */
#include "core_test.h"

#include "lat_predict.h"

static void zero_or_negative_horizon_is_identity(void **state)
{
    (void)state;
    const lat_pose_t p = { 12.5f, -3.25f, 2.0f };
    const float horizons[] = { 0.0f, -0.1f, NAN };
    for (unsigned i = 0; i < 3; i++) {
        const lat_pose_t q = lat_predict_pose(p, 20.0f, 1.0f, 0.3f, horizons[i]);
        assert_near(q.x_m, p.x_m, 0.0);
        assert_near(q.y_m, p.y_m, 0.0);
        assert_near(q.phi_rad, p.phi_rad, 0.0);
    }
    /* unchanged whatever the rates, even non-finite ones (lat_predict.h: bit-exact) */
    for (unsigned i = 0; i < 3; i++) {
        const lat_pose_t q = lat_predict_pose(p, INFINITY, -INFINITY, INFINITY, horizons[i]);
        assert_memory_equal(&q, &p, sizeof q);
    }
}

static void without_yaw_rate_moves_along_heading_in_body_axes(void **state)
{
    (void)state;
    /* heading +y: vx moves north, a positive (leftward) vy moves west */
    const lat_pose_t p = { 1.0f, 2.0f, (float)(M_PI / 2.0) };
    const lat_pose_t q = lat_predict_pose(p, 10.0f, 2.0f, 0.0f, 0.5f);
    assert_near(q.x_m, 1.0 - 2.0 * 0.5, 1e-5);
    assert_near(q.y_m, 2.0 + 10.0 * 0.5, 1e-5);
    assert_near(q.phi_rad, M_PI / 2.0, 1e-6);
    /* heading 30°: displacement is the body velocity rotated by 30° */
    const lat_pose_t r = { 0.0f, 0.0f, (float)(M_PI / 6.0) };
    const lat_pose_t s = lat_predict_pose(r, 4.0f, -1.0f, 0.0f, 0.25f);
    const double c = cos(M_PI / 6.0), sn = sin(M_PI / 6.0);
    assert_near(s.x_m, (4.0 * c + 1.0 * sn) * 0.25, 1e-6);
    assert_near(s.y_m, (-1.0 * c + 4.0 * sn) * 0.25, 1e-6);
    assert_near(s.phi_rad, M_PI / 6.0, 1e-7);
}

/* The displacement ∫ R(φ + φ̇s)·[vx, vy] ds by 2000-step Simpson in double: an oracle that
 * shares nothing with the closed form. */
static void integrate(double phi, double vx, double vy, double w, double t, double *dx, double *dy)
{
    const int n = 2000;
    const double h = t / n;
    double sx = 0.0, sy = 0.0;
    for (int i = 0; i <= n; i++) {
        const double a = phi + w * h * i;
        const double weight = (i == 0 || i == n) ? 1.0 : (i % 2 != 0 ? 4.0 : 2.0);
        sx += weight * (vx * cos(a) - vy * sin(a));
        sy += weight * (vx * sin(a) + vy * cos(a));
    }
    *dx = sx * h / 3.0;
    *dy = sy * h / 3.0;
}

static void matches_the_integrated_motion(void **state)
{
    (void)state;
    test_rng_t rng = { 77 };
    for (int n = 0; n < 3000; n++) {
        const double phi = test_rng_uniform(&rng, -M_PI, M_PI);
        const double vx = test_rng_uniform(&rng, 0.0, 40.0), vy = test_rng_uniform(&rng, -2.0, 2.0);
        /* half the cases around the series threshold h = φ̇·t/2 = 0.05, both sides */
        const double t = test_rng_uniform(&rng, 0.01, 1.0);
        const double w = n % 2 == 0 ? test_rng_uniform(&rng, -1.5, 1.5)
                                    : test_rng_uniform(&rng, 0.09, 0.11) / t * (n % 4 == 1 ? 1 : -1);
        const lat_pose_t p = { 3.0f, -7.0f, (float)phi };
        const lat_pose_t q = lat_predict_pose(p, (float)vx, (float)vy, (float)w, (float)t);
        double dx, dy;
        integrate((double)(float)phi, (double)(float)vx, (double)(float)vy, (double)(float)w,
                  (double)(float)t, &dx, &dy);
        const double tol = 2e-6 * (10.0 + fabs(vx) * t);
        assert_near(q.x_m, 3.0 + dx, tol);
        assert_near(q.y_m, -7.0 + dy, tol);
        assert_near(q.phi_rad, (double)(float)phi + (double)(float)w * (double)(float)t, 1e-6);
    }
}

/* A car driving a circle (any side slip) is predicted onto the same circle, at the arc length
 * |V|·t further: no inward offset as the straight-line step had (for R = 50 m, 30 m/s and
 * t = 0.1 s that was R·(1/cos(0.03) − 1) ≈ 2.3 cm outside... inwards of the path). */
static void a_car_on_a_circle_stays_on_it(void **state)
{
    (void)state;
    test_rng_t rng = { 4242 };
    for (int n = 0; n < 5000; n++) {
        const double radius = test_rng_uniform(&rng, 10.0, 2000.0);
        const double side = n % 2 == 0 ? 1.0 : -1.0; /* left or right turn */
        const double vx = test_rng_uniform(&rng, 1.0, 40.0), vy = test_rng_uniform(&rng, -1.0, 1.0);
        const double speed = hypot(vx, vy);
        const double w = side * speed / radius;
        const double phi = test_rng_uniform(&rng, -M_PI, M_PI);
        const double gamma = phi + atan2(vy, vx); /* direction of travel */
        const double cx = 100.0 - side * radius * sin(gamma), cy = -50.0 + side * radius * cos(gamma);
        const double t = test_rng_uniform(&rng, 0.0, 1.0);
        const lat_pose_t p = { 100.0f, -50.0f, (float)phi };
        const lat_pose_t q = lat_predict_pose(p, (float)vx, (float)vy, (float)w, (float)t);
        const double r_after = hypot(q.x_m - cx, q.y_m - cy);
        /* float32 of the inputs (radius · 1e-7 relative) and of the ~100 m coordinates */
        assert_near(r_after, radius, 2e-5 + 4e-7 * radius);
        /* and it has travelled the arc speed·t: the chord 2R·sin(speed·t/(2R)) */
        const double chord = hypot(q.x_m - 100.0, q.y_m + 50.0);
        assert_near(chord, 2.0 * radius * sin(speed * t / (2.0 * radius)), 2e-5 + 1e-6 * speed * t);
    }
}

int run_predict_tests(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(zero_or_negative_horizon_is_identity),
        cmocka_unit_test(without_yaw_rate_moves_along_heading_in_body_axes),
        cmocka_unit_test(matches_the_integrated_motion),
        cmocka_unit_test(a_car_on_a_circle_stays_on_it),
    };
    return cmocka_run_group_tests_name("predict", tests, NULL, NULL);
}
