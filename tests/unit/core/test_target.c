/* test_target.c — the latency preview walk against a double-precision walk of the chords. */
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

int run_target_tests(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(preview_walks_to_the_distance_or_the_end),
    };
    return cmocka_run_group_tests_name("target", tests, NULL, NULL);
}
