/* test_nearest_q.c — the windowed Q search against brute force over the same Q points. */
#include "coreq_test.h"
#include "latq_nearest.h"
#include "latq_traj.h"

#define N 2000u

static uint32_t brute_force(const latq_traj_point_t *p, uint32_t n, int32_t x, int32_t y)
{
    uint32_t best = 0;
    double best_d2 = INFINITY;
    for (uint32_t i = 0; i < n; i++) {
        const double dx = (double)x - p[i].x_q16, dy = (double)y - p[i].y_q16;
        if (dx * dx + dy * dy < best_d2) {
            best_d2 = dx * dx + dy * dy;
            best = i;
        }
    }
    return best;
}

static void windowed_equals_brute_force_along_a_drive(void **state)
{
    (void)state;
    static lat_traj_point_t fpts[N];
    static latq_traj_point_t qpts[N];
    test_rng_t rng = { 4 };
    const test_path_t lane = { TEST_PATH_LANE_CHANGE, 0 };
    test_path_points(&lane, 0.0, 0.25, N, 0.02, &rng, fpts);
    const lat_traj_t ft = { fpts, N, 0, 0, 7 };
    latq_traj_t t;
    assert_int_equal(latq_traj_init(&ft, qpts, N, &t, NULL), LATQ_TRAJ_OK);
    latq_ctx_t ctx = { 0 };
    uint32_t full = 0;
    for (int c = 0; c < 20000; c++) {
        /* forward at a varying pace with lateral noise, and now and then a jump */
        const double u = c % 997 == 0 ? test_rng_uniform(&rng, 0, 499) : 0.025 * (c % 19000);
        const test_path_sample_t p = test_path_at(&lane, u);
        const int32_t x = (int32_t)lround(ldexp(p.x + test_rng_gauss(&rng, 0.5), 16));
        const int32_t y = (int32_t)lround(ldexp(p.y + test_rng_gauss(&rng, 0.5), 16));
        const latq_nearest_t r = latq_nearest_find(&t, &ctx, x, y);
        assert_int_equal(r.index, brute_force(qpts, N, x, y));
        full += r.full_search;
        ctx = (latq_ctx_t){ .match_index = r.index, .traj_id = t.id, .have_match = true };
    }
    assert_true(full < 2000); /* mostly windowed */
}

/* when the window is the whole trajectory its edge minimum is the answer (no full search);
 * another trajectory's match, or a match beyond this one's end, starts a full search */
static void window_rules_on_short_and_changed_trajectories(void **state)
{
    (void)state;
    enum { SHORT = 20 };
    lat_traj_point_t fpts[SHORT];
    latq_traj_point_t qpts[SHORT];
    const test_path_t line = { TEST_PATH_STRAIGHT, 0 };
    test_path_points(&line, 0.0, 1.0, SHORT, 0.0, NULL, fpts);
    const lat_traj_t ft = { fpts, SHORT, 0, 0, 9 };
    latq_traj_t t;
    assert_int_equal(latq_traj_init(&ft, qpts, SHORT, &t, NULL), LATQ_TRAJ_OK);
    /* 5 m beyond the last point, along the line */
    const test_path_sample_t end = test_path_at(&line, SHORT - 1 + 5.0);
    const int32_t x = (int32_t)lround(ldexp(end.x, 16)), y = (int32_t)lround(ldexp(end.y, 16));
    const latq_ctx_t near_end = { .match_index = SHORT - 2, .traj_id = 9, .have_match = true };
    latq_nearest_t r = latq_nearest_find(&t, &near_end, x, y);
    assert_int_equal(r.index, brute_force(qpts, SHORT, x, y));
    assert_int_equal(r.index, SHORT - 1);
    assert_false(r.full_search);
    const latq_ctx_t other = { .match_index = SHORT - 2, .traj_id = 8, .have_match = true };
    r = latq_nearest_find(&t, &other, x, y);
    assert_true(r.full_search);
    assert_int_equal(r.index, SHORT - 1);
    const latq_ctx_t stale = { .match_index = SHORT, .traj_id = 9, .have_match = true };
    r = latq_nearest_find(&t, &stale, x, y);
    assert_true(r.full_search);
    assert_int_equal(r.index, SHORT - 1);
    /* a match on the last point itself is a valid window too */
    const latq_ctx_t at_end = { .match_index = SHORT - 1, .traj_id = 9, .have_match = true };
    r = latq_nearest_find(&t, &at_end, x, y);
    assert_int_equal(r.index, SHORT - 1);
    assert_false(r.full_search);
    const latq_ctx_t none = { .match_index = 0, .traj_id = 9, .have_match = false };
    r = latq_nearest_find(&t, &none, x, y);
    assert_true(r.full_search);
}

/* a window that starts at point 0 but ends before the last point is not the whole path: a
 * minimum on its far edge is not trusted (the car jumped ahead), the full search finds it */
static void a_window_at_the_start_is_not_the_whole_path(void **state)
{
    (void)state;
    static lat_traj_point_t fpts[N];
    static latq_traj_point_t qpts[N];
    const test_path_t line = { TEST_PATH_STRAIGHT, 0 };
    test_path_points(&line, 0.0, 1.0, N, 0.0, NULL, fpts);
    const lat_traj_t ft = { fpts, N, 0, 0, 5 };
    latq_traj_t t;
    assert_int_equal(latq_traj_init(&ft, qpts, N, &t, NULL), LATQ_TRAJ_OK);
    const test_path_sample_t p = test_path_at(&line, 300.0);
    const int32_t x = (int32_t)lround(ldexp(p.x, 16)), y = (int32_t)lround(ldexp(p.y, 16));
    const latq_ctx_t early = { .match_index = 10, .traj_id = 5, .have_match = true };
    const latq_nearest_t r = latq_nearest_find(&t, &early, x, y);
    assert_int_equal(r.index, 300);
    assert_true(r.full_search);
}

/* two points at the same distance: the lower index wins (lat_nearest.h) */
static void a_tie_keeps_the_lowest_index(void **state)
{
    (void)state;
    const latq_traj_point_t pts[3] = { { -65536, 0, 0, 0, 0 }, { 65536, 0, 0, 0, 0 },
                                       { 3 * 65536, 0, 0, 0, 0 } };
    const latq_nearest_t r = latq_nearest_in_range(pts, 0, 2, 0, 65536);
    assert_int_equal(r.index, 0);
    assert_true(r.dist2_q32 == (uint64_t)2 * 65536 * 65536);
}

static void traj_init_refuses_bad_points(void **state)
{
    (void)state;
    lat_traj_point_t p[3] = { { 0, 0, 0, 0 }, { 1, 0, 0, 0 }, { 2, 0, 0, 0 } };
    latq_traj_point_t q[3];
    latq_traj_t t;
    uint32_t bad = 99;
    lat_traj_t ft = { p, 3, 0, 0, 1 };
    assert_int_equal(latq_traj_init(&ft, q, 2, &t, &bad), LATQ_TRAJ_ERR_CAPACITY);
    p[2].kappa_1_m = 9.0f;
    assert_int_equal(latq_traj_init(&ft, q, 3, &t, &bad), LATQ_TRAJ_ERR_RANGE);
    assert_int_equal(bad, 2);
    assert_int_equal(t.count, 0);
    p[2].kappa_1_m = 0.0f;
    p[1].y_m = 40000.0f;
    assert_int_equal(latq_traj_init(&ft, q, 3, &t, &bad), LATQ_TRAJ_ERR_RANGE);
    assert_int_equal(bad, 1);
    p[1].y_m = NAN;
    assert_int_equal(latq_traj_init(&ft, q, 3, &t, &bad), LATQ_TRAJ_ERR_RANGE);
    ft.count = 1;
    assert_int_equal(latq_traj_init(&ft, q, 3, &t, &bad), LATQ_TRAJ_ERR_EMPTY);
}

int run_nearest_q_tests(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(windowed_equals_brute_force_along_a_drive),
        cmocka_unit_test(window_rules_on_short_and_changed_trajectories),
        cmocka_unit_test(a_window_at_the_start_is_not_the_whole_path),
        cmocka_unit_test(a_tie_keeps_the_lowest_index),
        cmocka_unit_test(traj_init_refuses_bad_points),
    };
    return cmocka_run_group_tests_name("nearest_q", tests, NULL, NULL);
}
