/* test_cycle.c — the whole cycle: the local frame far from the map origin, hold behaviour,
 * limits, the composition of the modules and the search window across cycles. */
#include "core_test.h"

#include <string.h>

#include "lat_cycle.h"

#define TRAJ_POINTS 6000u

static const float gains[LAT_N_STATES] = { 0.2f, 0.05f, 1.0f, 0.03f };

/* K rises linearly with v so that a wrong lookup speed shows */
static double rising_gain(double v, unsigned i) { return gains[i] * (1.0 + 0.01 * v); }

typedef struct {
    uint32_t table_words[2048];
    lat_table_t table;
    lat_traj_point_t points[TRAJ_POINTS];
    lat_traj_t traj;
    lat_vehicle_t veh;
    lat_ctx_t ctx;
} cycle_fixture_t;

static int setup_cycle(void **state)
{
    static cycle_fixture_t f;
    memset(&f, 0, sizeof f);
    const test_segment_t seg[] = { { 0.01, 0.5, 101 } };
    const size_t len = test_table_build(f.table_words, sizeof f.table_words, seg, 1, rising_gain);
    if (lat_table_open(&f.table, f.table_words, len) != LAT_TABLE_OK) {
        return -1;
    }
    /* a straight path along +x through the local origin, 1 m spacing, from x = −100 */
    for (uint32_t i = 0; i < 201; i++) {
        f.points[i] = (lat_traj_point_t){ (float)i - 100.0f, 0.0f, 0.0f, 0.0f };
    }
    f.traj = (lat_traj_t){ f.points, 201, 0, 0, 1 };
    f.veh = test_sedan();
    lat_cycle_reset(&f.ctx);
    *state = &f;
    return 0;
}

static lat_state_t state_at(float x_m, float y_m, float phi, float vx)
{
    const lat_state_t s = { (int32_t)lroundf(x_m * 1000.0f), (int32_t)lroundf(y_m * 1000.0f), phi,
                            vx, 0.0f, 0.0f };
    return s;
}

/* UTM-sized coordinates: pose at x = 500 000 m, trajectory origin 12.3 km away at most. The
 * expected errors come from the integer millimetres in double; a float32 map coordinate alone
 * would be off by up to 16 mm there (its ulp is 31 mm). */
static void far_from_origin_errors_to_a_millimetre(void **state)
{
    cycle_fixture_t *f = *state;
    const double theta = 0.7;
    for (uint32_t i = 0; i < 201; i++) {
        const double s = (double)i - 100.0;
        f->points[i] = (lat_traj_point_t){ (float)(s * cos(theta)), (float)(s * sin(theta)),
                                           (float)theta, 0.0f };
    }
    const lat_traj_t traj = { f->points, 201, 499987654, -1234567, 9 };
    test_rng_t rng = { 500000 };
    for (int n = 0; n < 2000; n++) {
        const double s = test_rng_uniform(&rng, -80.0, 80.0);
        const double lateral = test_rng_uniform(&rng, -3.0, 3.0);
        const double heading = theta + test_rng_uniform(&rng, -0.5, 0.5);
        const lat_state_t st = {
            .x_mm = (int32_t)llround(499987654.0 + 1000.0 * (s * cos(theta) - lateral * sin(theta))),
            .y_mm = (int32_t)llround(-1234567.0 + 1000.0 * (s * sin(theta) + lateral * cos(theta))),
            .phi_rad = (float)heading, .vx_m_s = 10.0f, .vy_m_s = 0.0f, .yaw_rate_rad_s = 0.0f,
        };
        if (n == 0) {
            assert_true(st.x_mm > 499900000 && st.x_mm < 500100000);
        }
        lat_result_t out;
        lat_cycle_run(&f->ctx, &f->veh, &f->table, &traj, &st, 0.01f, &out);
        const double dx = (st.x_mm - 499987654.0) / 1000.0, dy = (st.y_mm + 1234567.0) / 1000.0;
        /* the path is the line through the origin: e_d is the distance from that line */
        assert_near(out.e[LAT_E_D], -sin(theta) * dx + cos(theta) * dy, 1e-3);
        assert_near(out.pred_x_m, dx, 1e-3);
        assert_near(out.pred_y_m, dy, 1e-3);
        assert_near(out.e[LAT_E_PHI], (double)(float)heading - (double)(float)theta, 1e-6);
    }
}

static void holds_below_engage_speed(void **state)
{
    cycle_fixture_t *f = *state;
    lat_result_t out;
    lat_state_t st = state_at(3.0f, 0.5f, 0.0f, 5.0f);
    for (int i = 0; i < 5; i++) {
        lat_cycle_run(&f->ctx, &f->veh, &f->table, &f->traj, &st, 0.02f, &out);
    }
    const float engaged = out.delta_rad;
    assert_true(engaged < -0.01f); /* left of the path: steering right */
    st.vx_m_s = 0.5f;              /* engage speed is 1 m/s */
    const uint32_t flags = lat_cycle_run(&f->ctx, &f->veh, &f->table, &f->traj, &st, 0.02f, &out);
    assert_int_equal(flags & (LAT_FLAG_BELOW_ENGAGE | LAT_FLAG_REVERSE | LAT_FLAG_BAD_INPUT),
                     LAT_FLAG_BELOW_ENGAGE);
    assert_int_equal(out.flags, flags);
    assert_near(out.delta_rad, engaged, 0.0);
    assert_near(f->ctx.last_delta_rad, engaged, 0.0);
    /* the monitor still sees the errors and the gain at this speed */
    assert_near(out.e[LAT_E_D], 0.5, 1e-6);
    assert_int_equal(out.match_index, 103);
    assert_near(out.k[0], 0.2 * (1.0 + 0.01 * 0.5), 1e-6);
    assert_true(out.delta_unlimited_rad < 0.0f);
    /* back above the engage speed: control resumes from the held value */
    st.vx_m_s = 5.0f;
    lat_cycle_run(&f->ctx, &f->veh, &f->table, &f->traj, &st, 0.02f, &out);
    assert_int_equal(out.flags & LAT_FLAG_BELOW_ENGAGE, 0);
    assert_true(fabsf(out.delta_rad - engaged) <= 0.8f * 0.02f + 1e-6f);
}

static void refuses_reverse(void **state)
{
    cycle_fixture_t *f = *state;
    f->ctx.last_delta_rad = 0.1f;
    lat_result_t out;
    const lat_state_t st = state_at(-20.0f, -0.3f, 0.0f, -2.0f);
    const uint32_t flags = lat_cycle_run(&f->ctx, &f->veh, &f->table, &f->traj, &st, 0.02f, &out);
    assert_true((flags & LAT_FLAG_REVERSE) != 0);
    assert_int_equal(flags & (LAT_FLAG_BELOW_ENGAGE | LAT_FLAG_BAD_INPUT), 0);
    assert_near(out.delta_rad, 0.1f, 0.0);
    assert_near(f->ctx.last_delta_rad, 0.1f, 0.0);
    assert_near(out.e[LAT_E_D], -0.3, 1e-6);
    assert_near(out.e[LAT_E_D_DOT], 0.0, 1e-6);
}

static void bad_input_holds(void **state)
{
    cycle_fixture_t *f = *state;
    f->ctx.last_delta_rad = -0.05f;
    const lat_state_t good = state_at(1.0f, 0.2f, 0.0f, 8.0f);
    lat_result_t out;

    const float non_finite[] = { NAN, INFINITY, -INFINITY };
    for (unsigned i = 0; i < 3; i++) {
        for (unsigned field = 0; field < 4; field++) {
            lat_state_t st = good;
            float *targets[] = { &st.phi_rad, &st.vx_m_s, &st.vy_m_s, &st.yaw_rate_rad_s };
            *targets[field] = non_finite[i];
            assert_int_equal(lat_cycle_run(&f->ctx, &f->veh, &f->table, &f->traj, &st, 0.02f, &out),
                             LAT_FLAG_BAD_INPUT);
            assert_near(out.delta_rad, -0.05f, 0.0);
            assert_near(out.e[LAT_E_D], 0.0, 0.0); /* no errors from a non-finite state */
        }
    }
    /* dt not usable: held, but the errors are there */
    const float bad_dt[] = { 0.0f, -0.01f, NAN };
    for (unsigned i = 0; i < 3; i++) {
        const uint32_t flags =
            lat_cycle_run(&f->ctx, &f->veh, &f->table, &f->traj, &good, bad_dt[i], &out);
        assert_true((flags & LAT_FLAG_BAD_INPUT) != 0);
        assert_near(out.delta_rad, -0.05f, 0.0);
        assert_near(out.e[LAT_E_D], 0.2, 1e-6);
    }
    /* a vehicle with a positive cornering stiffness, an unopened table, a 1-point trajectory */
    lat_vehicle_t wrong_sign = f->veh;
    wrong_sign.cf_n_rad = 110000.0f;
    assert_int_equal(lat_cycle_run(&f->ctx, &wrong_sign, &f->table, &f->traj, &good, 0.02f, &out),
                     LAT_FLAG_BAD_INPUT);
    const lat_table_t unopened = { 0 };
    assert_int_equal(lat_cycle_run(&f->ctx, &f->veh, &unopened, &f->traj, &good, 0.02f, &out),
                     LAT_FLAG_BAD_INPUT);
    const lat_traj_t one_point = { f->points, 1, 0, 0, 1 };
    assert_int_equal(lat_cycle_run(&f->ctx, &f->veh, &f->table, &one_point, &good, 0.02f, &out),
                     LAT_FLAG_BAD_INPUT);
    assert_int_equal(lat_cycle_run(&f->ctx, &f->veh, &f->table, NULL, &good, 0.02f, &out),
                     LAT_FLAG_BAD_INPUT);
    assert_int_equal(lat_cycle_run(&f->ctx, &f->veh, &f->table, &f->traj, &good, 0.02f, NULL),
                     LAT_FLAG_BAD_INPUT);
    assert_int_equal(lat_cycle_run(NULL, &f->veh, &f->table, &f->traj, &good, 0.02f, &out),
                     LAT_FLAG_BAD_INPUT);
    assert_near(f->ctx.last_delta_rad, -0.05f, 0.0);
    /* a NaN heading in the matched trajectory point reaches the errors: held too */
    f->points[101].theta_rad = NAN;
    assert_true((lat_cycle_run(&f->ctx, &f->veh, &f->table, &f->traj, &good, 0.02f, &out) &
                 LAT_FLAG_BAD_INPUT) != 0);
    assert_near(out.delta_rad, -0.05f, 0.0);
}

/* NULL inputs and a trajectory without points are refused before anything runs. An absurd
 * but finite speed (1e30 m/s: vx² overflows in the feedforward) gives finite errors and a
 * non-finite command: held. */
static void null_inputs_and_overflowing_command_hold(void **state)
{
    cycle_fixture_t *f = *state;
    lat_cycle_hold(&f->ctx, 0.03f);
    const lat_ctx_t before = f->ctx;
    const lat_state_t good = state_at(1.0f, 0.2f, 0.0f, 8.0f);
    lat_result_t out;
    assert_int_equal(lat_cycle_run(&f->ctx, NULL, &f->table, &f->traj, &good, 0.02f, &out),
                     LAT_FLAG_BAD_INPUT);
    assert_int_equal(lat_cycle_run(&f->ctx, &f->veh, NULL, &f->traj, &good, 0.02f, &out),
                     LAT_FLAG_BAD_INPUT);
    assert_int_equal(lat_cycle_run(&f->ctx, &f->veh, &f->table, &f->traj, NULL, 0.02f, &out),
                     LAT_FLAG_BAD_INPUT);
    const lat_traj_t no_points = { NULL, 201, 0, 0, 1 };
    assert_int_equal(lat_cycle_run(&f->ctx, &f->veh, &f->table, &no_points, &good, 0.02f, &out),
                     LAT_FLAG_BAD_INPUT);
    assert_near(out.delta_rad, 0.03f, 0.0);
    assert_memory_equal(&before, &f->ctx, sizeof before);

    lat_state_t absurd = good;
    absurd.vx_m_s = 1e30f;
    const uint32_t flags = lat_cycle_run(&f->ctx, &f->veh, &f->table, &f->traj, &absurd, 0.02f, &out);
    assert_true((flags & LAT_FLAG_BAD_INPUT) != 0);
    for (unsigned i = 0; i < LAT_N_STATES; i++) {
        assert_true(isfinite(out.e[i]));
    }
    assert_true(isnan(out.delta_unlimited_rad) || isinf(out.delta_unlimited_rad));
    assert_near(out.delta_rad, 0.03f, 0.0);
}

/* PATH_END: the predicted pose matched the first or the last point (informational: the
 * command is not held). */
static void path_end_flags_both_ends(void **state)
{
    cycle_fixture_t *f = *state;
    lat_result_t out;
    const float xs[] = { -130.0f, 0.0f, 100.2f, 160.0f };
    const uint32_t expected_index[] = { 0, 100, 200, 200 };
    for (unsigned i = 0; i < 4; i++) {
        lat_cycle_reset(&f->ctx);
        const lat_state_t st = state_at(xs[i], 0.1f, 0.0f, 5.0f);
        const uint32_t flags = lat_cycle_run(&f->ctx, &f->veh, &f->table, &f->traj, &st, 0.02f, &out);
        assert_int_equal(out.match_index, expected_index[i]);
        const bool at_end = expected_index[i] == 0u || expected_index[i] == 200u;
        assert_int_equal((flags & LAT_FLAG_PATH_END) != 0, at_end);
        assert_int_equal(flags & LAT_FLAG_BAD_INPUT, 0);
        assert_true(out.delta_rad < 0.0f); /* steering back towards the line */
    }
}

/* The edges of the hold conditions: vx = 0 is standing (BELOW_ENGAGE), not reverse; vx equal
 * to the engage speed steers. A two-point trajectory is usable. */
static void hold_edges_and_the_shortest_trajectory(void **state)
{
    cycle_fixture_t *f = *state;
    lat_result_t out;
    lat_state_t st = state_at(3.0f, 0.5f, 0.0f, 0.0f);
    uint32_t flags = lat_cycle_run(&f->ctx, &f->veh, &f->table, &f->traj, &st, 0.02f, &out);
    assert_int_equal(flags & (LAT_FLAG_BELOW_ENGAGE | LAT_FLAG_REVERSE), LAT_FLAG_BELOW_ENGAGE);
    st.vx_m_s = f->veh.engage_speed_m_s;
    flags = lat_cycle_run(&f->ctx, &f->veh, &f->table, &f->traj, &st, 0.02f, &out);
    assert_int_equal(flags & (LAT_FLAG_BELOW_ENGAGE | LAT_FLAG_REVERSE | LAT_FLAG_BAD_INPUT), 0);
    assert_true(out.delta_rad < 0.0f);
    const lat_traj_t two = { &f->points[99], 2, 0, 0, 2 }; /* x = −1 and 0 */
    lat_cycle_reset(&f->ctx);
    st.vx_m_s = 5.0f;
    st.x_mm = -500;
    flags = lat_cycle_run(&f->ctx, &f->veh, &f->table, &two, &st, 0.02f, &out);
    assert_int_equal(flags & LAT_FLAG_BAD_INPUT, 0);
    assert_near(out.e[LAT_E_D], 0.5, 1e-6);
}

/* With a CARE table the model-free prediction follows what was sent. */
static void take_sent_without_a_model(void **state)
{
    cycle_fixture_t *f = *state;
    lat_result_t out;
    const lat_state_t st = state_at(3.0f, 0.5f, 0.0f, 5.0f);
    lat_cycle_run(&f->ctx, &f->veh, &f->table, &f->traj, &st, 0.02f, &out);
    assert_near(f->ctx.act_pred_rad, out.delta_rad, 0.0);
    const float hist1 = f->ctx.cmd_hist_rad[1];
    lat_cycle_take_sent(&f->ctx, &f->table, 0.25f * out.delta_rad);
    assert_near(f->ctx.act_pred_rad, 0.25f * out.delta_rad, 0.0);
    assert_near(f->ctx.last_delta_rad, 0.25f * out.delta_rad, 0.0);
    assert_near(f->ctx.cmd_hist_rad[0], 0.25f * out.delta_rad, 0.0);
    assert_near(f->ctx.cmd_hist_rad[1], hist1, 0.0);
}

/* 5 m left of a straight path: −K·e is far beyond −max_steer, so δ ramps down at
 * max_steer_rate·dt per cycle and then rests on the clamp. */
static void limits_act_and_flag(void **state)
{
    cycle_fixture_t *f = *state;
    const lat_state_t st = state_at(0.0f, 5.0f, 0.0f, 10.0f);
    const float dt = 0.01f, step = 0.8f * 0.01f;
    for (int n = 1; n <= 80; n++) {
        lat_result_t out;
        const uint32_t flags = lat_cycle_run(&f->ctx, &f->veh, &f->table, &f->traj, &st, dt, &out);
        assert_true(out.delta_unlimited_rad < -0.5f);
        assert_true((flags & LAT_FLAG_ANGLE_LIMIT) != 0);
        const double ramp = -(double)step * n;
        if (ramp > -0.5 + 1e-4) {
            assert_true((flags & LAT_FLAG_RATE_LIMIT) != 0);
            assert_near(out.delta_rad, ramp, 1e-5);
        } else if (ramp < -0.5 - 1e-4) {
            assert_int_equal(flags & LAT_FLAG_RATE_LIMIT, 0);
            assert_near(out.delta_rad, -0.5, 0.0);
        }
        assert_near(f->ctx.last_delta_rad, out.delta_rad, 0.0);
    }
}

/* The cycle's pieces fit: the predicted pose, K at vx, −K·e + δ_f, and on a lane-change drive
 * with preview the windowed match is the brute-force match of the predicted pose. */
static void composes_the_modules_on_a_drive(void **state)
{
    cycle_fixture_t *f = *state;
    test_rng_t rng = { 31337 };
    const test_path_t lane = { TEST_PATH_LANE_CHANGE, 0 };
    test_path_points(&lane, 0.0, 0.25, TRAJ_POINTS, 0.0, &rng, f->points);
    lat_traj_t traj = { f->points, TRAJ_POINTS, 0, 0, 40 };
    f->veh.preview_time_s = 0.3f;
    f->veh.max_steer_rate_rad_s = 100.0f; /* keep the rate limit out of the −K·e check */
    uint32_t full = 0;
    for (uint32_t c = 0; c < 3000; c++) {
        if (c == 1500) {
            traj.id = 41; /* a new trajectory (same content): one full search */
        }
        const double t = c * 0.02;
        const test_path_sample_t p = test_path_at(&lane, 5.0 + 12.0 * t);
        const double lat = 0.6 * sin(0.5 * t);
        lat_state_t st = {
            .x_mm = (int32_t)llround(1000.0 * (p.x - lat * sin(p.theta))),
            .y_mm = (int32_t)llround(1000.0 * (p.y + lat * cos(p.theta))),
            .phi_rad = (float)(p.theta + test_rng_gauss(&rng, 0.02)),
            .vx_m_s = (float)test_rng_uniform(&rng, 11.0, 13.0),
            .vy_m_s = (float)test_rng_gauss(&rng, 0.1),
            .yaw_rate_rad_s = (float)(p.kappa * 12.0 + test_rng_gauss(&rng, 0.01)),
        };
        lat_result_t out;
        const uint32_t flags = lat_cycle_run(&f->ctx, &f->veh, &f->table, &traj, &st, 0.02f, &out);
        full += (flags & LAT_FLAG_FULL_SEARCH) ? 1u : 0u;
        if ((c == 0 || c == 1500) != ((flags & LAT_FLAG_FULL_SEARCH) != 0)) {
            fail_msg("cycle %u: FULL_SEARCH flag %s", c, (flags & LAT_FLAG_FULL_SEARCH) ? "set" : "clear");
        }
        /* the prediction step (0.3 s) on the arc of constant yaw rate: the chord
         * 2·sin(φ̇t/2)/φ̇ along the mean heading φ + φ̇t/2 */
        const double x0 = st.x_mm / 1000.0, y0 = st.y_mm / 1000.0, ph = st.phi_rad;
        const double ts = 0.3, vx = st.vx_m_s, vy = st.vy_m_s, w = st.yaw_rate_rad_s;
        const double chord = 2.0 * sin(w * ts / 2.0) / w, mean = ph + w * ts / 2.0;
        const double px = x0 + chord * (vx * cos(mean) - vy * sin(mean));
        const double py = y0 + chord * (vy * cos(mean) + vx * sin(mean));
        assert_near(out.pred_x_m, px, 1e-4);
        assert_near(out.pred_y_m, py, 1e-4);
        assert_near(out.pred_phi_rad, ph + st.yaw_rate_rad_s * ts, 1e-6);
        assert_int_equal(out.match_index,
                         test_nearest_brute_force(f->points, TRAJ_POINTS, out.pred_x_m, out.pred_y_m));
        /* the matched point's normal offset of the predicted pose */
        const lat_traj_point_t *r = &f->points[out.match_index];
        const double ed = -sin((double)r->theta_rad) * (px - r->x_m) + cos((double)r->theta_rad) * (py - r->y_m);
        assert_near(out.e[LAT_E_D], ed, 2e-4);
        assert_near(out.k_r_1_m, r->kappa_1_m, 0.0);
        double ke = 0.0;
        for (unsigned i = 0; i < LAT_N_STATES; i++) {
            assert_near(out.k[i], gains[i] * (1.0 + 0.01 * vx), 1e-5);
            ke += (double)out.k[i] * (double)out.e[i];
        }
        assert_near(out.delta_unlimited_rad, -ke + (double)out.delta_ff_rad, 1e-5);
        if ((flags & LAT_FLAG_ANGLE_LIMIT) == 0) {
            assert_near(out.delta_rad, out.delta_unlimited_rad, 0.0);
        }
    }
    assert_int_equal(full, 2);
}

static void reset_clears_the_context(void **state)
{
    (void)state;
    lat_ctx_t ctx = { .match_index = 9, .traj_id = 3, .have_match = true, .last_delta_rad = 0.2f };
    lat_cycle_reset(&ctx);
    assert_int_equal(ctx.match_index, 0);
    assert_false(ctx.have_match);
    assert_near(ctx.last_delta_rad, 0.0, 0.0);
    assert_near(ctx.blend, 1.0, 0.0);
}

int run_cycle_tests(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test_setup(far_from_origin_errors_to_a_millimetre, setup_cycle),
        cmocka_unit_test_setup(holds_below_engage_speed, setup_cycle),
        cmocka_unit_test_setup(refuses_reverse, setup_cycle),
        cmocka_unit_test_setup(bad_input_holds, setup_cycle),
        cmocka_unit_test_setup(limits_act_and_flag, setup_cycle),
        cmocka_unit_test_setup(composes_the_modules_on_a_drive, setup_cycle),
        cmocka_unit_test_setup(null_inputs_and_overflowing_command_hold, setup_cycle),
        cmocka_unit_test_setup(path_end_flags_both_ends, setup_cycle),
        cmocka_unit_test_setup(take_sent_without_a_model, setup_cycle),
        cmocka_unit_test_setup(hold_edges_and_the_shortest_trajectory, setup_cycle),
        cmocka_unit_test(reset_clears_the_context),
    };
    return cmocka_run_group_tests_name("cycle", tests, NULL, NULL);
}
