/* test_target.c — the latency preview walk against a double-precision walk of the chords, the
 * car's lead against the single-track model's group delay in complex double. */
#include "core_test.h"

#include "lat_target.h"

#define N 50u

/* the first point whose walked chord length (double) is ≥ d, or the last one */
static uint32_t walk(const lat_traj_point_t *p, uint32_t from, double d)
{
    uint32_t j = from;
    double s = 0.0;
    while (j + 1u < N && s < d) {
        s += hypot((double)p[j + 1u].x_m - p[j].x_m, (double)p[j + 1u].y_m - p[j].y_m);
        j++;
    }
    return j;
}

static void preview_walks_to_the_distance_or_the_end(void **state)
{
    (void)state;
    lat_traj_point_t pts[N];
    test_rng_t rng = { 5 };
    const test_path_t circle = { TEST_PATH_CIRCLE, 30.0 };
    test_path_points(&circle, 0.0, 0.7, N, 0.05, &rng, pts);
    const lat_traj_t traj = { pts, N, 0, 0, 1 };
    for (int n = 0; n < 2000; n++) {
        const uint32_t from = (uint32_t)test_rng_uniform(&rng, 0.0, (double)N);
        /* distances up to twice the path: many walks end at the last point */
        const float d = (float)test_rng_uniform(&rng, -1.0, 70.0);
        const uint32_t got = lat_target_preview_index(&traj, from, d);
        if (got != walk(pts, from, d)) {
            fail_msg("from %u, %.3f m: %u, expected %u", from, (double)d, got, walk(pts, from, d));
        }
    }
    assert_int_equal(lat_target_preview_index(&traj, 3, 1e9f), N - 1u);
    assert_int_equal(lat_target_preview_index(&traj, N - 1u, 5.0f), N - 1u);
    assert_int_equal(lat_target_preview_index(&traj, 7, NAN), 7);
    assert_int_equal(lat_target_preview_index(&traj, 7, 0.0f), 7);
}

/* 1 + K·vx²/L in double, K = (m/L)(a/cr − b/cf) */
static double yaw_stiffness(const lat_vehicle_t *v, double vx)
{
    const double L = (double)v->a_m + v->b_m;
    return 1.0 + v->m_kg / (L * L) * ((double)v->a_m / v->cr_n_rad - (double)v->b_m / v->cf_n_rad) *
                     vx * vx;
}

static void lead_is_the_lateral_acceleration_group_delay(void **state)
{
    (void)state;
    /* the sedan by hand (lat_target.h): A = 0.010304 s²/m, 1 + K·v²/L = 2.031 at 27.8 m/s */
    const lat_vehicle_t sedan = test_sedan();
    assert_near(lat_target_response_lead_m(&sedan, 27.8f), 2.026, 2e-3);
    assert_near(lat_target_response_lead_m(&sedan, -27.8f), 2.026, 2e-3);
    assert_near(lat_target_response_lead_m(&sedan, 10.0f), 0.0, 0.0); /* the −b term wins */
    assert_near(lat_target_response_lead_m(&sedan, 0.0f), 0.0, 0.0);
    test_rng_t rng = { 23 };
    unsigned positive = 0, cut = 0;
    for (int n = 0; n < 4000; n++) {
        const lat_vehicle_t v = test_random_chassis(&rng);
        const double vx = test_rng_uniform(&rng, 0.5, 50.0);
        const double ys = yaw_stiffness(&v, vx);
        const float got = lat_target_response_lead_m(&v, (float)vx);
        if (fabs(ys - LAT_TARGET_LEAD_MIN_FRACTION) < 1e-5) {
            continue; /* the float and double sides of the cut */
        }
        if (ys <= LAT_TARGET_LEAD_MIN_FRACTION) {
            cut++;
            if (fabsf(got) > 0.0f) {
                fail_msg("draw %d at %.2f m/s: 1 + K v^2/L = %.4f, lead %.4g, expected 0", n, vx, ys,
                         (double)got);
            }
            continue;
        }
        const double lead = test_lateral_lead_m(&v, vx);
        const double want = lead > 0.0 ? lead : 0.0;
        positive += want > 0.0;
        /* float rounding of A·vx²/(1 + K·vx²/L) before b is taken off */
        const double tol = 2e-6 * (want + v.b_m) / (ys < 1.0 ? ys : 1.0) + 1e-6;
        if (!(fabs(got - want) <= tol)) {
            fail_msg("draw %d at %.2f m/s: lead %.6f m, oracle %.6f m", n, vx, (double)got, want);
        }
    }
    /* both branches and the zero floor were exercised */
    assert_true(positive > 1000u);
    assert_true(cut > 100u);
}

int run_target_tests(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(preview_walks_to_the_distance_or_the_end),
        cmocka_unit_test(lead_is_the_lateral_acceleration_group_delay),
    };
    return cmocka_run_group_tests_name("target", tests, NULL, NULL);
}
