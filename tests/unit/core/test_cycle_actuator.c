/* test_cycle_actuator.c — the dare-actuator law in the whole cycle: steady state with the
 * latency preview, the augmented state, the increment and its limits, the command history and
 * the actuator estimate, the measured angle, the blend, and lat_cycle_hold. The oracle is the
 * spec's equations in double, evaluated on a copy of the context taken before each cycle. */
#include "core_test.h"

#include <string.h>

#include "lat_cycle.h"

#define N_POINTS 2000u
#define DELAY_S 0.035 /* m = 3 whole periods, θ = 5 ms: both g0 and g1 act */
#define LAG_S 0.1     /* test_table_build_method's lag */
#define N_DELAY 4u
#define N_GAINS (5u + N_DELAY)

/* gains of a plausible sign pattern, rising with v so a wrong lookup speed shows */
static const double BASE[N_GAINS] = { 0.02, 0.004, 0.09, 0.006, 0.05, 0.3, -0.05, -0.04, -0.03 };
static double gain(double v, unsigned i) { return BASE[i] * (1.0 + 0.02 * v); }
/* the same for a longer history: the gains beyond BASE are 0 */
static double gain_or_zero(double v, unsigned i) { return i < N_GAINS ? gain(v, i) : 0.0; }

typedef struct {
    uint32_t table_words[4096];
    lat_table_t table;
    lat_traj_point_t points[N_POINTS];
    lat_traj_t traj;
    lat_vehicle_t veh;
    lat_ctx_t ctx;
} fixture_t;

static int setup(void **state)
{
    static fixture_t f;
    memset(&f, 0, sizeof f);
    const test_segment_t seg[] = { { 1.0, 1.0, 50 } };
    const size_t len = test_table_build_method(f.table_words, sizeof f.table_words, seg, 1,
                                               LAT_METHOD_DARE_ACTUATOR, DELAY_S, gain);
    if (lat_table_open(&f.table, f.table_words, len) != LAT_TABLE_OK || f.table.n_delay != N_DELAY) {
        return -1;
    }
    /* a left circle of radius 80 m then (from point 1000) a right one of 40 m: the preview
     * point's curvature differs from the matched one's near the switch; 0.25 m spacing */
    test_rng_t rng = { 1 };
    const test_path_t left = { TEST_PATH_CIRCLE, 80.0 };
    test_path_points(&left, 0.0, 0.25, N_POINTS, 0.0, &rng, f.points);
    for (uint32_t i = 1000; i < N_POINTS; i++) {
        f.points[i].kappa_1_m = -1.0f / 40.0f;
    }
    f.traj = (lat_traj_t){ f.points, N_POINTS, 0, 0, 1 };
    f.veh = test_sedan();
    f.veh.max_feedback_lat_error_m = 0.3f;
    lat_cycle_reset(&f.ctx);
    *state = &f;
    return 0;
}

/* The spec's law in double: x̃, Δu = −K·x̃, rate then angle limit. */
typedef struct {
    double delta_ss, e_phi_ss, du, u, pred_next;
    uint32_t preview;
    uint32_t flags;
} expected_t;

static uint32_t walk(const lat_traj_point_t *p, uint32_t n, uint32_t from, double d)
{
    uint32_t j = from;
    double s = 0.0;
    while (j + 1 < n && s < d) {
        s += hypot((double)p[j + 1].x_m - p[j].x_m, (double)p[j + 1].y_m - p[j].y_m);
        j++;
    }
    return j;
}

static expected_t law(const fixture_t *f, const lat_ctx_t *before, const lat_state_t *st,
                      const lat_result_t *out, double dt)
{
    const lat_vehicle_t *v = &f->veh;
    const double a = v->a_m, b = v->b_m, cf = v->cf_n_rad, cr = v->cr_n_rad, m = v->m_kg;
    const double L = a + b, vx = st->vx_m_s;
    expected_t x = { 0 };
    x.preview = walk(f->points, N_POINTS, out->match_index, vx * (DELAY_S + LAG_S));
    const double kap = f->points[out->match_index].kappa_1_m, kff = f->points[x.preview].kappa_1_m;
    /* φ̇ = vx·κ, vy = b·φ̇ + vx·(m·vx·φ̇·a/L)/cr, δ_ss = (vy + a·φ̇)/vx − (m·vx·φ̇·b/L)/cf */
    const double wff = vx * kff, vyff = b * wff + vx * (m * vx * wff * a / L) / cr;
    x.delta_ss = (vyff + a * wff) / vx - (m * vx * wff * b / L) / cf;
    const double w = vx * kap, vy = b * w + vx * (m * vx * w * a / L) / cr;
    x.e_phi_ss = -vy / vx;
    const double alpha = fmin(fmax((double)before->blend, 0.0), 1.0);
    const double emax = v->max_feedback_lat_error_m;
    const double dhat = before->measured_valid ? before->measured_delta_rad : before->act_pred_rad;
    const double xt[N_GAINS] = {
        fmin(fmax((double)out->e[0], -emax), emax) * alpha, out->e[1] * alpha,
        (out->e[2] - x.e_phi_ss) * alpha, out->e[3] * alpha, dhat - x.delta_ss,
        before->cmd_hist_rad[0] - x.delta_ss, before->cmd_hist_rad[1] - x.delta_ss,
        before->cmd_hist_rad[2] - x.delta_ss, before->cmd_hist_rad[3] - x.delta_ss,
    };
    for (unsigned i = 0; i < N_GAINS; i++) {
        x.du -= gain(vx, i) * xt[i];
    }
    const double step = (double)v->max_steer_rate_rad_s * dt;
    double du = x.du;
    if (fabs(du) > step) {
        du = copysign(step, du);
        x.flags |= LAT_FLAG_RATE_LIMIT;
    }
    x.u = before->cmd_hist_rad[0] + du;
    if (fabs(x.u) > v->max_steer_rad) {
        x.u = copysign((double)v->max_steer_rad, x.u);
        x.flags |= LAT_FLAG_ANGLE_LIMIT;
    }
    /* δ[k+1] = φ·δ[k] + g0·u[k−3] + g1·u[k−4]: D = 3·ts + 5 ms */
    const double ts = 0.01, th = DELAY_S - 3 * ts;
    const double phi = exp(-ts / LAG_S), g0 = 1 - exp(-(ts - th) / LAG_S),
                 g1 = exp(-(ts - th) / LAG_S) * (1 - exp(-th / LAG_S));
    x.pred_next = phi * dhat + g0 * before->cmd_hist_rad[2] + g1 * before->cmd_hist_rad[3];
    return x;
}

static lat_state_t on_circle(double s, double lateral, double heading_err, float vx)
{
    const double r = 80.0, th = s / r;
    const double x = r * sin(th) - lateral * sin(th), y = r * (1 - cos(th)) + lateral * cos(th);
    const lat_state_t st = { (int32_t)llround(x * 1000), (int32_t)llround(y * 1000),
                             (float)(th + heading_err), vx, 0.1f, (float)(vx / r) };
    return st;
}

static void check_cycle(fixture_t *f, const lat_state_t *st, double tol)
{
    const lat_ctx_t before = f->ctx;
    lat_result_t out;
    const uint32_t flags = lat_cycle_run(&f->ctx, &f->veh, &f->table, &f->traj, st, 0.01f, &out);
    const expected_t x = law(f, &before, st, &out, 0.01);
    assert_int_equal(flags & (LAT_FLAG_BAD_INPUT | LAT_FLAG_REVERSE | LAT_FLAG_BELOW_ENGAGE), 0);
    assert_int_equal(out.n_gains, N_GAINS);
    assert_int_equal(out.preview_index, x.preview);
    assert_near(out.delta_ff_rad, x.delta_ss, 1e-6);
    assert_near(out.delta_unlimited_rad, before.cmd_hist_rad[0] + x.du, tol);
    assert_near(out.delta_rad, x.u, tol);
    assert_int_equal(flags & (LAT_FLAG_RATE_LIMIT | LAT_FLAG_ANGLE_LIMIT), x.flags);
    /* what was sent is history; the estimate moves with the model */
    assert_near(f->ctx.cmd_hist_rad[0], out.delta_rad, 0.0);
    assert_near(f->ctx.last_delta_rad, out.delta_rad, 0.0);
    for (unsigned i = 1; i < LAT_MAX_DELAY_STATES; i++) {
        assert_near(f->ctx.cmd_hist_rad[i], before.cmd_hist_rad[i - 1], 0.0);
    }
    assert_near(out.act_pred_rad, before.act_pred_rad, 0.0);
    assert_near(out.act_delta_rad, before.measured_valid ? before.measured_delta_rad
                                                         : before.act_pred_rad, 0.0);
    assert_near(f->ctx.act_pred_rad, x.pred_next, 1e-6);
}

/* Drive along the circle across the curvature switch, off the path, with random blend and
 * sometimes a measured angle: every cycle is the spec's law. */
static void follows_the_law_over_a_drive(void **state)
{
    fixture_t *f = *state;
    test_rng_t rng = { 99 };
    for (int n = 0; n < 600; n++) {
        const double s = 200.0 + 0.2 * n;
        const lat_state_t st = on_circle(s, 0.6 * sin(0.02 * n) + test_rng_gauss(&rng, 0.05),
                                         test_rng_gauss(&rng, 0.02),
                                         (float)test_rng_uniform(&rng, 14.0, 16.0));
        f->ctx.blend = (float)(n < 100 ? n / 100.0 : 1.0);
        f->ctx.measured_valid = n % 7 == 3;
        f->ctx.measured_delta_rad = f->ctx.act_pred_rad + (float)test_rng_gauss(&rng, 0.01);
        check_cycle(f, &st, 1e-6);
    }
}

/* 3 m off: e_d is fed back at most ±0.3 m, Δu is clamped to the rate limit, and the history
 * keeps the limited commands (no windup: once the error is gone there is nothing to unwind). */
static void large_offset_is_clamped_without_windup(void **state)
{
    fixture_t *f = *state;
    for (int n = 0; n < 200; n++) {
        const lat_state_t st = on_circle(100.0, 3.0, 0.0, 15.0f);
        check_cycle(f, &st, 1e-6);
    }
    f->veh.max_steer_rate_rad_s = 0.01f; /* every cycle rate-limited */
    for (int n = 0; n < 50; n++) {
        const lat_state_t st = on_circle(100.0 + n, -2.0, 0.1, 15.0f);
        lat_ctx_t before = f->ctx;
        check_cycle(f, &st, 1e-6);
        assert_near(fabsf(f->ctx.last_delta_rad - before.last_delta_rad), 0.01 * 0.01, 1e-7);
    }
}

/* Not steering: lat_cycle_hold sets history and estimate to the held angle, so the first
 * active command starts there and moves by at most one rate step. Below the engage speed the
 * output is held and the history follows it. */
static void hold_is_bumpless(void **state)
{
    fixture_t *f = *state;
    lat_cycle_hold(&f->ctx, 0.12f);
    for (unsigned i = 0; i < LAT_MAX_DELAY_STATES; i++) {
        assert_near(f->ctx.cmd_hist_rad[i], 0.12f, 0.0);
    }
    assert_near(f->ctx.act_pred_rad, 0.12f, 0.0);
    assert_near(f->ctx.act_delta_rad, 0.12f, 0.0);
    const lat_state_t st = on_circle(50.0, 1.0, 0.0, 15.0f);
    lat_state_t slow = st;
    slow.vx_m_s = 0.5f;
    lat_result_t out;
    const uint32_t flags = lat_cycle_run(&f->ctx, &f->veh, &f->table, &f->traj, &slow, 0.01f, &out);
    assert_true((flags & LAT_FLAG_BELOW_ENGAGE) != 0);
    assert_near(out.delta_rad, 0.12f, 0.0);
    assert_near(f->ctx.cmd_hist_rad[0], 0.12f, 0.0);
    assert_near(f->ctx.act_pred_rad, 0.12, 1e-7); /* a steady angle predicts itself */
    lat_cycle_run(&f->ctx, &f->veh, &f->table, &f->traj, &st, 0.01f, &out);
    assert_true(fabs(out.delta_rad - 0.12) <= 0.8 * 0.01 + 1e-7);
}

static void bad_blend_measured_or_clamp_hold(void **state)
{
    fixture_t *f = *state;
    const lat_state_t st = on_circle(50.0, 0.2, 0.0, 15.0f);
    lat_result_t out;
    lat_cycle_hold(&f->ctx, 0.05f);
    f->ctx.blend = NAN;
    assert_true((lat_cycle_run(&f->ctx, &f->veh, &f->table, &f->traj, &st, 0.01f, &out) &
                 LAT_FLAG_BAD_INPUT) != 0);
    assert_near(out.delta_rad, 0.05f, 0.0);
    f->ctx.blend = 1.0f;
    f->ctx.measured_valid = true;
    f->ctx.measured_delta_rad = INFINITY;
    assert_true((lat_cycle_run(&f->ctx, &f->veh, &f->table, &f->traj, &st, 0.01f, &out) &
                 LAT_FLAG_BAD_INPUT) != 0);
    assert_near(out.delta_rad, 0.05f, 0.0);
    f->ctx.measured_valid = false;
    /* a dare-actuator table needs a positive feedback clamp: refused before anything runs */
    f->veh.max_feedback_lat_error_m = 0.0f;
    const lat_ctx_t before = f->ctx;
    assert_int_equal(lat_cycle_run(&f->ctx, &f->veh, &f->table, &f->traj, &st, 0.01f, &out),
                     LAT_FLAG_BAD_INPUT);
    assert_memory_equal(&before, &f->ctx, sizeof before);
    /* blend 0: only the actuator part acts (the errors do not matter) */
    f->veh.max_feedback_lat_error_m = 0.3f;
    f->ctx.blend = 0.0f;
    lat_ctx_t c1 = f->ctx, c2 = f->ctx;
    lat_result_t o1, o2;
    const lat_state_t far = on_circle(50.0, 2.0, 0.1, 15.0f);
    lat_cycle_run(&c1, &f->veh, &f->table, &f->traj, &st, 0.01f, &o1);
    lat_cycle_run(&c2, &f->veh, &f->table, &f->traj, &far, 0.01f, &o2);
    assert_near(o1.delta_rad, o2.delta_rad, 1e-7);
}

/* The blend is clamped to [0, 1] before it weights the errors (the oracle clamps too). */
static void blend_outside_the_unit_interval_is_clamped(void **state)
{
    fixture_t *f = *state;
    const float blends[] = { 1.5f, -0.5f, 40.0f, -INFINITY };
    for (unsigned n = 0; n < 4; n++) {
        f->ctx.blend = blends[n];
        const lat_state_t st = on_circle(120.0 + n, 0.25, 0.02, 15.0f);
        check_cycle(f, &st, 1e-6);
    }
    /* blend 1.5 acts as 1 exactly */
    lat_ctx_t c1 = f->ctx, c2 = f->ctx;
    c1.blend = 1.0f;
    c2.blend = 1.5f;
    const lat_state_t st = on_circle(130.0, 0.25, 0.02, 15.0f);
    lat_result_t o1, o2;
    lat_cycle_run(&c1, &f->veh, &f->table, &f->traj, &st, 0.01f, &o1);
    lat_cycle_run(&c2, &f->veh, &f->table, &f->traj, &st, 0.01f, &o2);
    assert_near(o1.delta_rad, o2.delta_rad, 0.0);
}

/* A table struct whose counts exceed the ctx's arrays (a caller that filled it by hand) or a
 * non-finite feedback clamp is refused before anything runs. */
static void table_beyond_the_ctx_arrays_is_refused(void **state)
{
    fixture_t *f = *state;
    const lat_state_t st = on_circle(50.0, 0.2, 0.0, 15.0f);
    lat_result_t out;
    lat_cycle_hold(&f->ctx, 0.07f);
    const lat_ctx_t before = f->ctx;
    lat_table_t t = f->table;
    t.n_delay = LAT_MAX_DELAY_STATES + 1u;
    t.n_gains = LAT_X_HIST + t.n_delay;
    assert_int_equal(lat_cycle_run(&f->ctx, &f->veh, &t, &f->traj, &st, 0.01f, &out),
                     LAT_FLAG_BAD_INPUT);
    t = f->table;
    t.n_gains = N_GAINS - 1u;
    assert_int_equal(lat_cycle_run(&f->ctx, &f->veh, &t, &f->traj, &st, 0.01f, &out),
                     LAT_FLAG_BAD_INPUT);
    t = f->table;
    t.act_m = LAT_MAX_DELAY_STATES + 1u;
    assert_int_equal(lat_cycle_run(&f->ctx, &f->veh, &t, &f->traj, &st, 0.01f, &out),
                     LAT_FLAG_BAD_INPUT);
    lat_vehicle_t veh = f->veh;
    veh.max_feedback_lat_error_m = NAN;
    assert_int_equal(lat_cycle_run(&f->ctx, &veh, &f->table, &f->traj, &st, 0.01f, &out),
                     LAT_FLAG_BAD_INPUT);
    assert_near(out.delta_rad, 0.07f, 0.0);
    assert_memory_equal(&before, &f->ctx, sizeof before);
    /* the limits themselves are accepted: 160 ms is 16 history states and act_m 16 */
    uint32_t words[4096];
    const test_segment_t seg[] = { { 1.0, 1.0, 50 } };
    const size_t len = test_table_build_method(words, sizeof words, seg, 1,
                                               LAT_METHOD_DARE_ACTUATOR, 0.16, gain_or_zero);
    assert_int_equal(lat_table_open(&t, words, len), LAT_TABLE_OK);
    assert_int_equal(t.n_delay, LAT_MAX_DELAY_STATES);
    assert_int_equal(t.act_m, LAT_MAX_DELAY_STATES);
    assert_int_equal(lat_cycle_run(&f->ctx, &f->veh, &t, &f->traj, &st, 0.01f, &out) &
                         LAT_FLAG_BAD_INPUT, 0);
    assert_int_equal(out.n_gains, LAT_X_HIST + LAT_MAX_DELAY_STATES);
}

/* The augmented law clamps e_d, so an infinite e_d alone would give a finite command: the
 * cycle still refuses it. A trajectory beyond the float range of the errors (points at
 * ±3e38 m, heading π/4) makes e_d = +inf with every other error finite (κ·e_d = inf puts the
 * curvature guard on, so φ̇_e stays finite). */
static void infinite_lateral_error_holds_despite_the_clamp(void **state)
{
    fixture_t *f = *state;
    lat_traj_point_t far[2] = { { 3e38f, -3e38f, (float)(M_PI / 4), 0.01f },
                                { 3e38f, -3e38f, (float)(M_PI / 4), 0.01f } };
    const lat_traj_t traj = { far, 2, 0, 0, 77 };
    f->veh.theta_ref = LAT_THETA_REF_APOLLO;
    lat_cycle_hold(&f->ctx, 0.04f);
    const lat_state_t st = { 0, 0, 0.5f, 15.0f, 0.0f, 0.0f };
    lat_result_t out;
    const uint32_t flags = lat_cycle_run(&f->ctx, &f->veh, &f->table, &traj, &st, 0.01f, &out);
    assert_true(isinf(out.e[LAT_E_D]));
    for (unsigned i = 1; i < LAT_N_STATES; i++) {
        assert_true(isfinite(out.e[i]));
    }
    assert_true(isfinite(out.delta_unlimited_rad));
    assert_true((flags & LAT_FLAG_BAD_INPUT) != 0);
    assert_near(out.delta_rad, 0.04f, 0.0);
}

/* A later stage sent less than the core asked: lat_cycle_take_sent makes that the history's
 * newest command and, with a delay under one period (the model reads this cycle's command),
 * the prediction what the model gives for it. */
static void take_sent_rewrites_history_and_prediction(void **state)
{
    fixture_t *f = *state;
    uint32_t words[4096];
    const test_segment_t seg[] = { { 1.0, 1.0, 50 } };
    const size_t len = test_table_build_method(words, sizeof words, seg, 1,
                                               LAT_METHOD_DARE_ACTUATOR, 0.004, gain);
    lat_table_t t;
    assert_int_equal(lat_table_open(&t, words, len), LAT_TABLE_OK);
    assert_int_equal(t.act_m, 0);
    lat_cycle_hold(&f->ctx, 0.02f);
    const lat_state_t st = on_circle(60.0, 1.5, 0.0, 15.0f);
    lat_result_t out;
    const lat_ctx_t before = f->ctx;
    lat_cycle_run(&f->ctx, &f->veh, &t, &f->traj, &st, 0.01f, &out);
    const float sent = 0.5f * out.delta_rad;
    lat_cycle_take_sent(&f->ctx, &t, sent);
    assert_near(f->ctx.last_delta_rad, sent, 0.0);
    assert_near(f->ctx.cmd_hist_rad[0], sent, 0.0);
    assert_near(f->ctx.cmd_hist_rad[1], before.cmd_hist_rad[0], 0.0);
    /* θ = 4 ms: φ·δ̂ + g0·u[k] + g1·u[k−1] */
    const double ts = 0.01, th = 0.004;
    const double phi = exp(-ts / LAG_S), g0 = 1 - exp(-(ts - th) / LAG_S),
                 g1 = exp(-(ts - th) / LAG_S) * (1 - exp(-th / LAG_S));
    assert_near(f->ctx.act_pred_rad, phi * 0.02 + g0 * sent + g1 * 0.02, 1e-7);

    /* with the fixture's 35 ms (act_m = 3) the prediction read only older commands: kept */
    lat_cycle_hold(&f->ctx, 0.02f);
    lat_cycle_run(&f->ctx, &f->veh, &f->table, &f->traj, &st, 0.01f, &out);
    const float pred = f->ctx.act_pred_rad;
    lat_cycle_take_sent(&f->ctx, &f->table, 0.5f * out.delta_rad);
    assert_near(f->ctx.act_pred_rad, pred, 0.0);
    assert_near(f->ctx.cmd_hist_rad[0], 0.5f * out.delta_rad, 0.0);
}

int run_cycle_actuator_tests(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test_setup(follows_the_law_over_a_drive, setup),
        cmocka_unit_test_setup(large_offset_is_clamped_without_windup, setup),
        cmocka_unit_test_setup(hold_is_bumpless, setup),
        cmocka_unit_test_setup(bad_blend_measured_or_clamp_hold, setup),
        cmocka_unit_test_setup(take_sent_rewrites_history_and_prediction, setup),
        cmocka_unit_test_setup(blend_outside_the_unit_interval_is_clamped, setup),
        cmocka_unit_test_setup(table_beyond_the_ctx_arrays_is_refused, setup),
        cmocka_unit_test_setup(infinite_lateral_error_holds_despite_the_clamp, setup),
    };
    return cmocka_run_group_tests_name("cycle (dare-actuator)", tests, NULL, NULL);
}
