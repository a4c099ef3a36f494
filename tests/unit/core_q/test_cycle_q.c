/* test_cycle_q.c — latq_cycle_run: a hand-computed straight-path case and the hold rules. */
#include <string.h>

#include "coreq_test.h"
#include "latq_cycle.h"
#include "latq_traj.h"
#include "latq_vehicle.h"

static const double K[4] = { 0.3, 0.2, 1.5, 0.1 };
static double const_gain(double v, unsigned i) { (void)v; return K[i]; }

#define N_PTS 200u

typedef struct {
    uint32_t words[256];
    lat_table_t ft;
    int32_t gains[8 * LAT_N_STATES];
    latq_table_t table;
    lat_traj_point_t fpts[N_PTS];
    latq_traj_point_t qpts[N_PTS];
    latq_traj_t traj;
    latq_vehicle_t veh;
    latq_ctx_t ctx;
} fixture_t;

static int setup(void **state)
{
    static fixture_t f;
    memset(&f, 0, sizeof f);
    const test_segment_t seg[] = { { 0.01, 10.0, 6 } };
    const size_t len = test_table_build(f.words, sizeof f.words, seg, 1, const_gain);
    if (lat_table_open(&f.ft, f.words, len) != LAT_TABLE_OK ||
        !latq_table_init(&f.ft, f.gains, 8 * LAT_N_STATES, &f.table)) {
        return -1;
    }
    const test_path_t line = { TEST_PATH_STRAIGHT, 0 };
    test_path_points(&line, 0.0, 0.5, N_PTS, 0.0, NULL, f.fpts);
    const lat_traj_t ft = { f.fpts, N_PTS, 1000, -2000, 3 }; /* origin 1 m east, 2 m south */
    const lat_vehicle_t v = test_sedan();
    if (latq_traj_init(&ft, f.qpts, N_PTS, &f.traj, NULL) != LATQ_TRAJ_OK ||
        !latq_vehicle_init(&v, &f.veh)) {
        return -1;
    }
    *state = &f;
    return 0;
}

/* 0.5 m left of the point at u = 10 m, heading 0.05 rad off the path */
static lat_state_t beside_the_line(float vx)
{
    const double th = 0.3, u = 10.0, off = 0.5;
    const double x = u * cos(th) - off * sin(th) + 1.0, y = u * sin(th) + off * cos(th) - 2.0;
    return (lat_state_t){ (int32_t)lround(x * 1000), (int32_t)lround(y * 1000), (float)(th + 0.05),
                          vx, 0.1f, 0.02f };
}

static void straight_line_command_matches_the_equations(void **state)
{
    fixture_t *f = *state;
    const lat_state_t s = beside_the_line(10.0f);
    latq_result_t r;
    latq_cycle_run(&f->ctx, &f->veh, &f->table, &f->traj, &s, 0.01f, &r);
    /* oracle in double from the mm pose */
    const double th = 0.3, u = 10.0;
    const double dx = s.x_mm / 1000.0 - 1.0 - u * cos(th), dy = s.y_mm / 1000.0 + 2.0 - u * sin(th);
    const double e_d = -sin(th) * dx + cos(th) * dy;
    const double he = (double)s.phi_rad - th;
    const double e[4] = { e_d, 0.1 * cos(he) + 10.0 * sin(he), he, (double)0.02f };
    double cmd = 0.0;
    for (int i = 0; i < 4; i++) {
        cmd -= K[i] * e[i];
    }
    assert_int_equal(r.saturations, 0);
    assert_int_equal(r.match_index, 20);
    assert_near(q_to_double(r.e_d_q16, LATQ_POS_FRAC), e[0], 3e-5);
    assert_near(q_to_double(r.e_d_dot_q20, LATQ_SPEED_FRAC), e[1], 1e-5);
    assert_near(q_to_double(r.e_phi_q29, LATQ_RAD_FRAC), e[2], 1e-7);
    assert_near(q_to_double(r.e_phi_dot_q24, LATQ_RATE_FRAC), e[3], 1e-7);
    assert_int_equal(r.delta_ff_q24, 0); /* κ = 0 */
    assert_near(q_to_double(r.delta_unlimited_q24, LATQ_DELTA_FRAC), cmd, 2e-5);
    /* from rest the rate limit allows 0.8 rad/s · 0.01 s */
    assert_near(q_to_double(r.delta_q24, LATQ_DELTA_FRAC), -0.008, 1e-7);
    assert_int_equal(r.flags, LAT_FLAG_FULL_SEARCH | LAT_FLAG_RATE_LIMIT);
    latq_cycle_run(&f->ctx, &f->veh, &f->table, &f->traj, &s, 0.01f, &r);
    assert_int_equal(r.flags, LAT_FLAG_RATE_LIMIT); /* windowed now */
    assert_near(q_to_double(r.delta_q24, LATQ_DELTA_FRAC), -0.016, 1e-7);
}

/* past either end of the path the match is that end point, and PATH_END says so */
static void path_ends_are_flagged(void **state)
{
    fixture_t *f = *state;
    const double th = 0.3;
    const double us[] = { -5.0, 105.0 }; /* the 200 points span u = 0 .. 99.5 m */
    const uint32_t want[] = { 0, N_PTS - 1 };
    for (int i = 0; i < 2; i++) {
        const lat_state_t s = { (int32_t)lround((us[i] * cos(th) + 1.0) * 1000),
                                (int32_t)lround((us[i] * sin(th) - 2.0) * 1000), (float)th,
                                10.0f, 0.0f, 0.0f };
        latq_result_t r;
        latq_cycle_reset(&f->ctx);
        latq_cycle_run(&f->ctx, &f->veh, &f->table, &f->traj, &s, 0.01f, &r);
        assert_int_equal(r.match_index, want[i]);
        assert_true(r.flags & LAT_FLAG_PATH_END);
    }
    const lat_state_t mid = beside_the_line(10.0f);
    latq_result_t r;
    latq_cycle_run(&f->ctx, &f->veh, &f->table, &f->traj, &mid, 0.01f, &r);
    assert_false(r.flags & LAT_FLAG_PATH_END);
}

static void assert_refused(fixture_t *f, const latq_vehicle_t *veh, const latq_table_t *table,
                           const lat_state_t *s)
{
    const latq_ctx_t before = f->ctx;
    latq_result_t r;
    assert_int_equal(latq_cycle_run(&f->ctx, veh, table, &f->traj, s, 0.01f, &r),
                     LAT_FLAG_BAD_INPUT);
    assert_int_equal(r.delta_q24, before.last_delta_q24);
    assert_int_equal(r.e_d_q16, 0);
    assert_int_equal(r.k_q24[0], 0);
    assert_memory_equal(&f->ctx, &before, sizeof before);
}

static void bad_inputs_are_refused_and_held(void **state)
{
    fixture_t *f = *state;
    f->ctx.last_delta_q24 = 12345;
    const lat_state_t good = beside_the_line(10.0f);
    lat_state_t s = good;
    s.phi_rad = NAN;
    assert_refused(f, &f->veh, &f->table, &s);
    s = good;
    s.vx_m_s = 3000.0f; /* outside Q20 */
    assert_refused(f, &f->veh, &f->table, &s);
    s = good;
    s.x_mm += 40000000; /* 40 km: outside Q16 */
    assert_refused(f, &f->veh, &f->table, &s);
    s = good;
    s.yaw_rate_rad_s = INFINITY;
    assert_refused(f, &f->veh, &f->table, &s);
    const latq_table_t unopened = { 0 };
    assert_refused(f, &f->veh, &unopened, &good);
    const latq_vehicle_t no_vehicle = { 0 };
    assert_refused(f, &no_vehicle, &f->table, &good);
    assert_int_equal(latq_cycle_run(&f->ctx, &f->veh, &f->table, &f->traj, &good, 0.01f, NULL),
                     LAT_FLAG_BAD_INPUT);
}

static void assert_refused_traj(fixture_t *f, const latq_traj_t *traj, const lat_state_t *s)
{
    const latq_ctx_t before = f->ctx;
    latq_result_t r;
    assert_int_equal(latq_cycle_run(&f->ctx, &f->veh, &f->table, traj, s, 0.01f, &r),
                     LAT_FLAG_BAD_INPUT);
    assert_int_equal(r.delta_q24, before.last_delta_q24);
    assert_memory_equal(&f->ctx, &before, sizeof before);
}

static void missing_or_unusable_inputs_are_refused(void **state)
{
    fixture_t *f = *state;
    f->ctx.last_delta_q24 = -4321;
    const lat_state_t good = beside_the_line(10.0f);
    lat_state_t s = good;
    s.vy_m_s = -3000.0f; /* outside Q20 */
    assert_refused(f, &f->veh, &f->table, &s);
    s = good;
    s.x_mm -= 40000000; /* 40 km west: outside Q16 on the negative side */
    assert_refused(f, &f->veh, &f->table, &s);
    s = good;
    s.y_mm = f->traj.origin_y_mm - 16384000; /* 16 384 m exactly: the first distance refused */
    assert_refused(f, &f->veh, &f->table, &s);
    s.y_mm += 1; /* one mm inside: accepted */
    latq_result_t r;
    latq_ctx_t ctx = f->ctx;
    assert_false(latq_cycle_run(&ctx, &f->veh, &f->table, &f->traj, &s, 0.01f, &r) &
                 LAT_FLAG_BAD_INPUT);
    assert_refused(f, NULL, &f->table, &good);
    assert_refused(f, &f->veh, NULL, &good);
    assert_refused(f, &f->veh, &f->table, NULL);
    assert_refused_traj(f, NULL, &good);
    latq_vehicle_t no_steer = f->veh;
    no_steer.max_steer_q24 = 0;
    assert_refused(f, &no_steer, &f->table, &good);
    latq_traj_t t = f->traj;
    t.points = NULL;
    assert_refused_traj(f, &t, &good);
    t = f->traj;
    t.count = 1;
    assert_refused_traj(f, &t, &good);
    /* a dare-actuator table needs the feedback clamp (latq_vehicle.h) */
    latq_table_t aug = f->table;
    aug.method = LAT_METHOD_DARE_ACTUATOR;
    latq_vehicle_t no_clamp = f->veh;
    no_clamp.max_fb_lat_error_q16 = 0;
    assert_refused(f, &no_clamp, &aug, &good);
    /* no context: refused, and the result says so */
    assert_int_equal(latq_cycle_run(NULL, &f->veh, &f->table, &f->traj, &good, 0.01f, &r),
                     LAT_FLAG_BAD_INPUT);
    assert_int_equal(r.flags, LAT_FLAG_BAD_INPUT);
    assert_int_equal(r.delta_q24, 0);
}

static void holds_keep_the_last_output(void **state)
{
    fixture_t *f = *state;
    f->ctx.last_delta_q24 = -777;
    latq_result_t r;
    lat_state_t s = beside_the_line(-1e-30f); /* rounds to 0 in Q20, still reverse */
    assert_true(latq_cycle_run(&f->ctx, &f->veh, &f->table, &f->traj, &s, 0.01f, &r) &
                LAT_FLAG_REVERSE);
    assert_false(r.flags & LAT_FLAG_BELOW_ENGAGE);
    assert_int_equal(r.delta_q24, -777);
    s = beside_the_line(-0.0f); /* −0 is not reverse */
    latq_cycle_run(&f->ctx, &f->veh, &f->table, &f->traj, &s, 0.01f, &r);
    assert_true(r.flags & LAT_FLAG_BELOW_ENGAGE);
    assert_false(r.flags & LAT_FLAG_REVERSE);
    s = beside_the_line(10.0f);
    latq_cycle_run(&f->ctx, &f->veh, &f->table, &f->traj, &s, 0.0f, &r); /* dt = 0 */
    assert_true(r.flags & LAT_FLAG_BAD_INPUT);
    assert_int_equal(r.delta_q24, -777);
    assert_near(q_to_double(r.e_d_q16, LATQ_POS_FRAC), 0.5, 1e-3); /* errors still computed */
    assert_int_equal(f->ctx.last_delta_q24, -777);
    latq_cycle_run(&f->ctx, &f->veh, &f->table, &f->traj, &s, 200.0f, &r); /* dt beyond Q24 */
    assert_true(r.flags & LAT_FLAG_BAD_INPUT);
    assert_int_equal(r.delta_q24, -777);
}

/* each input limit on its accepted side: 16 384 m less 1 mm east (16 384 m exactly is
 * refused), dt of one Q24 lsb, vx exactly the engage speed (engaged: held only below it), a
 * 2-point trajectory, max steer of one lsb, a dare-actuator table with a feedback clamp of one
 * lsb */
static void each_input_limit_is_accepted_on_its_side(void **state)
{
    fixture_t *f = *state;
    const lat_state_t good = beside_the_line(10.0f);
    lat_state_t s = good;
    s.x_mm = f->traj.origin_x_mm + 16384000;
    assert_refused(f, &f->veh, &f->table, &s);
    s.x_mm -= 1;
    latq_result_t r;
    latq_ctx_t ctx = f->ctx;
    assert_false(latq_cycle_run(&ctx, &f->veh, &f->table, &f->traj, &s, 0.01f, &r) &
                 LAT_FLAG_BAD_INPUT);
    ctx = f->ctx;
    assert_false(latq_cycle_run(&ctx, &f->veh, &f->table, &f->traj, &good, ldexpf(1.0f, -24),
                                &r) & LAT_FLAG_BAD_INPUT);
    s = good;
    s.vx_m_s = 1.0f; /* the sedan's engage speed, exact in Q20 */
    assert_int_equal(f->veh.engage_speed_q20, 1 << 20);
    ctx = f->ctx;
    assert_false(latq_cycle_run(&ctx, &f->veh, &f->table, &f->traj, &s, 0.01f, &r) &
                 (LAT_FLAG_BELOW_ENGAGE | LAT_FLAG_BAD_INPUT));
    latq_traj_t two = f->traj;
    two.count = 2;
    ctx = f->ctx;
    assert_false(latq_cycle_run(&ctx, &f->veh, &f->table, &two, &good, 0.01f, &r) &
                 LAT_FLAG_BAD_INPUT);
    latq_vehicle_t tiny = f->veh;
    tiny.max_steer_q24 = 1;
    ctx = f->ctx;
    assert_false(latq_cycle_run(&ctx, &tiny, &f->table, &f->traj, &good, 0.01f, &r) &
                 LAT_FLAG_BAD_INPUT);
    assert_true(r.delta_q24 >= -1 && r.delta_q24 <= 1);
    latq_table_t aug = f->table;
    aug.method = LAT_METHOD_DARE_ACTUATOR;
    latq_vehicle_t clamp = f->veh;
    clamp.max_fb_lat_error_q16 = 1;
    ctx = f->ctx;
    assert_false(latq_cycle_run(&ctx, &clamp, &aug, &f->traj, &good, 0.01f, &r) &
                 LAT_FLAG_BAD_INPUT);
}

/* the lecture law's actuator estimate follows its output u: δ (Q24) widened to Q28, whether
 * the cycle steered or held */
static void lecture_law_estimate_follows_the_output(void **state)
{
    fixture_t *f = *state;
    latq_result_t r;
    const lat_state_t s = beside_the_line(10.0f);
    latq_cycle_run(&f->ctx, &f->veh, &f->table, &f->traj, &s, 0.01f, &r);
    assert_int_equal(r.flags & (LAT_FLAG_BELOW_ENGAGE | LAT_FLAG_BAD_INPUT), 0);
    assert_true(r.delta_q24 != 0);
    assert_int_equal(f->ctx.act_pred_q28, r.delta_q24 * 16);
    assert_int_equal(f->ctx.cmd_hist_q28[0], r.delta_q24 * 16);
    const int32_t steered = r.delta_q24;
    const lat_state_t slow = beside_the_line(0.5f);
    latq_cycle_run(&f->ctx, &f->veh, &f->table, &f->traj, &slow, 0.01f, &r);
    assert_true(r.flags & LAT_FLAG_BELOW_ENGAGE);
    assert_int_equal(r.delta_q24, steered);
    assert_int_equal(f->ctx.act_pred_q28, steered * 16);
}

static void vehicle_init_refuses_what_the_float_core_refuses_or_does_not_fit(void **state)
{
    (void)state;
    latq_vehicle_t q;
    lat_vehicle_t v = test_sedan();
    v.cf_n_rad = 1000.0f;
    assert_false(latq_vehicle_init(&v, &q));
    v = test_sedan();
    v.a_m = 200.0f; /* wheelbase outside Q24 m */
    assert_false(latq_vehicle_init(&v, &q));
    v = test_sedan();
    v.theta_ref = (lat_theta_ref_t)7;
    assert_false(latq_vehicle_init(&v, &q));
    assert_int_equal(q.max_steer_q24, 0);
    assert_false(latq_vehicle_init(NULL, &q));
}

int run_cycle_q_tests(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test_setup(straight_line_command_matches_the_equations, setup),
        cmocka_unit_test_setup(path_ends_are_flagged, setup),
        cmocka_unit_test_setup(bad_inputs_are_refused_and_held, setup),
        cmocka_unit_test_setup(missing_or_unusable_inputs_are_refused, setup),
        cmocka_unit_test_setup(holds_keep_the_last_output, setup),
        cmocka_unit_test_setup(each_input_limit_is_accepted_on_its_side, setup),
        cmocka_unit_test_setup(lecture_law_estimate_follows_the_output, setup),
        cmocka_unit_test(vehicle_init_refuses_what_the_float_core_refuses_or_does_not_fit),
    };
    return cmocka_run_group_tests_name("cycle_q", tests, NULL, NULL);
}
