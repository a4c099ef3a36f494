/* test_nearest.c — the windowed search returns exactly what a full search returns on long
 * realistic drives, and falls back to the full search when it must. */
#include "core_test.h"

#include <string.h>

#include "lat_nearest.h"

#define MAX_POINTS 20000u

static lat_traj_point_t points[MAX_POINTS];

typedef struct {
    const char *name;
    test_path_t path;
    double du;          /* point spacing (in the path parameter) */
    uint32_t n_points;
    double point_noise_m;
    double u_start, speed, dt_s; /* the drive: u = u_start + speed·t */
    uint32_t cycles;
    uint32_t jump_every; /* 0 = never; else a localisation jump of +jump_u every so many cycles */
    double jump_u;
} drive_t;

static const drive_t drives[] = {
    { "straight", { TEST_PATH_STRAIGHT, 0 }, 0.5, 4000, 0.0, 5.0, 15.0, 0.02, 6000, 0, 0 },
    { "circle", { TEST_PATH_CIRCLE, 60.0 }, 0.2, 1650, 0.0, 2.0, 8.0, 0.02, 2000, 0, 0 },
    { "lane change", { TEST_PATH_LANE_CHANGE, 0 }, 0.25, 6000, 0.0, 10.0, 20.0, 0.01, 7000,
      0, 0 },
    { "sparse circle", { TEST_PATH_CIRCLE, 200.0 }, 8.0, 120, 0.0, 5.0, 12.0, 0.02, 3500, 0, 0 },
    { "noisy lane change", { TEST_PATH_LANE_CHANGE, 0 }, 0.3, 4000, 0.05, 3.0, 10.0, 0.02, 5500,
      0, 0 },
    { "dense and fast", { TEST_PATH_STRAIGHT, 0 }, 0.05, 20000, 0.0, 2.0, 40.0, 0.01, 2400, 0,
      0 },
    { "past both ends", { TEST_PATH_STRAIGHT, 0 }, 1.0, 100, 0.0, -30.0, 10.0, 0.01, 1600, 0,
      0 },
    { "localisation jumps", { TEST_PATH_LANE_CHANGE, 0 }, 0.25, 8000, 0.0, 10.0, 15.0, 0.02,
      4000, 700, 150.0 },
    /* one closed lap of points (2π·60 m at 0.2 m), driven twice round: past the last point the
     * nearest one is the first again */
    { "closed lap twice", { TEST_PATH_CIRCLE, 60.0 }, 0.2, 1885, 0.0, 0.0, 15.0, 0.02, 2600, 0,
      0 },
};

static void run_drive(const drive_t *d)
{
    test_rng_t rng = { 0x9E3779B97F4A7C15ull };
    test_path_points(&d->path, 0.0, d->du, d->n_points, d->point_noise_m, &rng, points);
    const lat_traj_t traj = { points, d->n_points, 0, 0, 77 };
    lat_ctx_t ctx;
    memset(&ctx, 0, sizeof ctx);
    uint32_t full = 0, jumps = 0, path_end = 0;
    double u_offset = 0.0;
    for (uint32_t c = 0; c < d->cycles; c++) {
        if (d->jump_every != 0 && c != 0 && c % d->jump_every == 0) {
            u_offset += d->jump_u;
            jumps++;
        }
        const double t = c * d->dt_s;
        const double u = d->u_start + u_offset + d->speed * t;
        const test_path_sample_t p = test_path_at(&d->path, u);
        /* weave ±0.8 m around the path with 5 cm localisation noise */
        const double lateral = 0.8 * sin(0.4 * t) + test_rng_gauss(&rng, 0.05);
        const float x = (float)(p.x - lateral * sin(p.theta));
        const float y = (float)(p.y + lateral * cos(p.theta));

        const lat_nearest_t got = lat_nearest_find(&traj, &ctx, x, y);
        const uint32_t expected = test_nearest_brute_force(points, d->n_points, x, y);
        if (got.index != expected) {
            fail_msg("%s, cycle %u: windowed %u, full %u", d->name, c, got.index, expected);
        }
        const bool at_end = got.index == 0 || got.index == d->n_points - 1;
        /* beyond an end of the path every cycle is a full search by design: not counted */
        full += (got.full_search && !at_end) ? 1u : 0u;
        path_end += at_end ? 1u : 0u;
        ctx.match_index = got.index;
        ctx.traj_id = traj.id;
        ctx.have_match = true;
    }
    /* the window did the work: a full search on the first cycle and after each jump only
     * (a very fast vehicle on very dense points may leave the window now and then) */
    if (full > 1u + jumps + d->cycles / 100u) {
        fail_msg("%s: %u full searches in %u cycles", d->name, full, d->cycles);
    }
    if (d->u_start < 0.0) {
        assert_true(path_end > 100u); /* the drive really left the path at both ends */
    }
    print_message("  %-20s %5u cycles, %4u points, %u full searches\n", d->name, d->cycles,
                  d->n_points, full);
}

static void windowed_equals_full_on_drives(void **state)
{
    (void)state;
    for (size_t i = 0; i < sizeof drives / sizeof drives[0]; i++) {
        run_drive(&drives[i]);
    }
}

static lat_traj_t straight_traj(void)
{
    test_rng_t rng = { 1 };
    const test_path_t straight = { TEST_PATH_STRAIGHT, 0 };
    test_path_points(&straight, 0.0, 1.0, 500, 0.0, &rng, points);
    const lat_traj_t t = { points, 500, 0, 0, 5 };
    return t;
}

static void falls_back_when_it_must(void **state)
{
    (void)state;
    const lat_traj_t traj = straight_traj();
    const float x = (float)(200.0 * cos(0.3)), y = (float)(200.0 * sin(0.3));
    lat_ctx_t ctx = { .match_index = 198, .traj_id = 5, .have_match = true };
    lat_nearest_t r = lat_nearest_find(&traj, &ctx, x, y);
    assert_false(r.full_search); /* steady state: the window */
    assert_int_equal(r.index, 200);

    ctx.have_match = false; /* no match yet */
    r = lat_nearest_find(&traj, &ctx, x, y);
    assert_true(r.full_search);
    assert_int_equal(r.index, 200);

    ctx.have_match = true;
    ctx.traj_id = 6; /* a new trajectory */
    r = lat_nearest_find(&traj, &ctx, x, y);
    assert_true(r.full_search);
    assert_int_equal(r.index, 200);

    ctx.traj_id = 5;
    ctx.match_index = 900; /* stale index past the end */
    r = lat_nearest_find(&traj, &ctx, x, y);
    assert_true(r.full_search);
    assert_int_equal(r.index, 200);

    ctx.match_index = 100; /* the vehicle is 100 points ahead: the window's minimum is its edge */
    r = lat_nearest_find(&traj, &ctx, x, y);
    assert_true(r.full_search);
    assert_int_equal(r.index, 200);

    ctx.match_index = 480; /* beyond the path end: the end point is checked by a full search */
    r = lat_nearest_find(&traj, &ctx, 1000.0f, 400.0f);
    assert_true(r.full_search);
    assert_int_equal(r.index, 499);

    ctx.match_index = 470; /* near the end but on the path: the window is trusted */
    r = lat_nearest_find(&traj, &ctx, (float)(485.0 * cos(0.3)), (float)(485.0 * sin(0.3)) + 1.0f);
    assert_false(r.full_search);
    assert_int_equal(r.index, 485);
}

static void ties_take_the_lowest_index(void **state)
{
    (void)state;
    /* two identical points (a stop on the path) and a vehicle exactly on them */
    lat_traj_point_t pts[6] = {
        { 0, 0, 0, 0 }, { 1, 0, 0, 0 }, { 2, 0, 0, 0 }, { 2, 0, 0, 0 }, { 3, 0, 0, 0 },
        { 4, 0, 0, 0 },
    };
    const lat_traj_t traj = { pts, 6, 0, 0, 1 };
    lat_ctx_t ctx = { 0 };
    assert_int_equal(lat_nearest_find(&traj, &ctx, 2.0f, 0.5f).index, 2);
    ctx = (lat_ctx_t){ .match_index = 3, .traj_id = 1, .have_match = true };
    assert_int_equal(lat_nearest_find(&traj, &ctx, 2.0f, 0.5f).index, 2);
    /* equidistant from points 1 and 2 */
    assert_int_equal(lat_nearest_in_range(pts, 0, 5, 1.5f, 1.0f).index, 1);
}

/* The search never reads past count: points after the trajectory in the same buffer lie
 * exactly at the query and must not be chosen. A window that spans the whole trajectory is
 * trusted on its edges, and a last match at the last point keeps the window. */
static void bounds_of_the_search(void **state)
{
    (void)state;
    lat_traj_point_t pts[12];
    for (unsigned i = 0; i < 12; i++) {
        pts[i] = (lat_traj_point_t){ (float)i, 0.0f, 0.0f, 0.0f };
    }
    pts[10] = pts[11] = (lat_traj_point_t){ 20.0f, 5.0f, 0.0f, 0.0f };
    const lat_traj_t traj = { pts, 10, 0, 0, 3 };
    lat_ctx_t ctx = { 0 };
    lat_nearest_t r = lat_nearest_find(&traj, &ctx, 20.0f, 5.0f);
    assert_true(r.full_search);
    assert_int_equal(r.index, 9);
    /* 10 points, all within the window of match 2: the minimum on its first point is trusted */
    ctx = (lat_ctx_t){ .match_index = 2, .traj_id = 3, .have_match = true };
    r = lat_nearest_find(&traj, &ctx, -0.5f, 0.3f);
    assert_false(r.full_search);
    assert_int_equal(r.index, 0);
    r = lat_nearest_find(&traj, &ctx, 20.0f, 5.0f); /* and on its last */
    assert_false(r.full_search);
    assert_int_equal(r.index, 9);
    /* a long trajectory, last match on its last point, vehicle a few points back: windowed */
    static lat_traj_point_t line[200];
    for (unsigned i = 0; i < 200; i++) {
        line[i] = (lat_traj_point_t){ (float)i, 0.0f, 0.0f, 0.0f };
    }
    const lat_traj_t long_traj = { line, 200, 0, 0, 4 };
    ctx = (lat_ctx_t){ .match_index = 199, .traj_id = 4, .have_match = true };
    r = lat_nearest_find(&long_traj, &ctx, 196.2f, 0.5f);
    assert_false(r.full_search);
    assert_int_equal(r.index, 196);
}

int run_nearest_tests(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(windowed_equals_full_on_drives),
        cmocka_unit_test(falls_back_when_it_must),
        cmocka_unit_test(ties_take_the_lowest_index),
        cmocka_unit_test(bounds_of_the_search),
    };
    return cmocka_run_group_tests_name("nearest", tests, NULL, NULL);
}
