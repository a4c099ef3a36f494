/*
 * test_actuator_monitor.c — firmware/app/actuator_monitor.h against an independent EPS: the
 * delay + first-order lag integrated here at 100 kHz (explicit Euler on the continuous model,
 * not the monitor's exact ZOH recursion), driven by the same piecewise-constant commands.
 */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include "actuator_monitor.h"

#define T_NS 10000000ll
#define T_S 0.01

/** The continuous EPS: δ̇ = (u(t − D) − δ)/τ, u held over each 10 ms cycle. */
typedef struct {
    double delay_s, lag_s, delta;
    double cmds[4096];
    int n;
} eps_t;

static void eps_run_cycle(eps_t *e, int k)
{
    const int sub = 1000;
    const double h = T_S / sub;
    for (int i = 0; i < sub; i++) {
        const double t = k * T_S + i * h - e->delay_s;
        const int j = (int)floor(t / T_S + 1e-9);
        const double u = j < 0 ? 0.0 : e->cmds[j]; /* before the first command: held at 0 */
        e->delta += h * (u - e->delta) / e->lag_s;
    }
}

static void test_a_healthy_eps_stays_within_a_milliradian(void **state)
{
    (void)state;
    static const float delays[] = {0.0f, 0.03f, 0.045f, 0.08f};
    for (size_t c = 0; c < 4; c++) {
        app_actuator_monitor_t m;
        assert_true(app_actuator_monitor_init(&m, delays[c], 0.1f, 0.01f, 0.05f, 0.3f));
        static eps_t e;
        e = (eps_t){.delay_s = delays[c], .lag_s = 0.1, .delta = 0.0};
        double worst = 0.0;
        for (int k = 0; k < 400; k++) {
            assert_false(app_actuator_monitor_check(&m, true, (float)e.delta, k * T_NS));
            worst = fmax(worst, fabs((double)m.residual_rad));
            const double u = 0.2 * sin(0.02 * k) + (k % 100 < 50 ? 0.05 : -0.05);
            e.cmds[k] = u;
            app_actuator_monitor_follow(&m, (float)u);
            eps_run_cycle(&e, k);
        }
        print_message("delay %.3f s: worst residual %.2e rad\n", (double)delays[c], worst);
        assert_true(worst < 1e-3);
    }
}

static void test_a_stuck_wheel_is_a_fault_after_the_mismatch_time(void **state)
{
    (void)state;
    app_actuator_monitor_t m;
    assert_true(app_actuator_monitor_init(&m, 0.03f, 0.1f, 0.01f, 0.05f, 0.3f));
    assert_false(app_actuator_monitor_check(&m, true, 0.0f, 0));
    int first_fault = -1, first_over = -1;
    for (int k = 0; k < 200 && first_fault < 0; k++) {
        if (k > 0 && app_actuator_monitor_check(&m, true, 0.0f, k * T_NS)) {
            first_fault = k;
        }
        if (first_over < 0 && fabsf(m.residual_rad) > 0.05f) {
            first_over = k;
        }
        app_actuator_monitor_follow(&m, 0.2f); /* commanded 0.2 rad, the wheel stays at 0 */
    }
    /* the model passes 0.05 rad after the 30 ms delay and 0.1·ln(4/3) = 29 ms of lag, i.e.
     * between 59 and 70 ms; the fault exactly 0.3 s (30 cycles) after the first cycle over */
    assert_true(first_over >= 6 && first_over <= 7);
    assert_int_equal(first_fault, first_over + 30);
}

static void test_a_short_mismatch_or_a_missing_frame_is_no_fault(void **state)
{
    (void)state;
    app_actuator_monitor_t m;
    assert_true(app_actuator_monitor_init(&m, 0.0f, 0.1f, 0.01f, 0.05f, 0.3f));
    assert_false(app_actuator_monitor_check(&m, true, 0.0f, 0));
    for (int k = 1; k < 200; k++) {
        const float measured = (k / 20) % 2 == 0 ? 0.0f : 0.08f; /* 0.2 s out, 0.2 s in */
        assert_false(app_actuator_monitor_check(&m, k % 7 != 0, measured, k * T_NS));
        app_actuator_monitor_follow(&m, 0.0f);
    }
}

static void test_restart_starts_again_from_the_measured_angle(void **state)
{
    (void)state;
    app_actuator_monitor_t m;
    assert_true(app_actuator_monitor_init(&m, 0.03f, 0.1f, 0.01f, 0.05f, 0.3f));
    app_actuator_monitor_restart(&m);
    assert_false(app_actuator_monitor_check(&m, true, 0.3f, 0)); /* not steering: no judgment */
    assert_float_equal(m.est_rad, 0.3f, 0.0f);
    app_actuator_monitor_follow(&m, 0.3f);
    assert_false(app_actuator_monitor_check(&m, true, 0.3f, T_NS));
    assert_float_equal(m.residual_rad, 0.0f, 1e-6f);
}

static void test_steering_without_a_measured_angle_starts_the_model_from_the_command(void **state)
{
    (void)state;
    app_actuator_monitor_t m;
    assert_true(app_actuator_monitor_init(&m, 0.03f, 0.1f, 0.01f, 0.05f, 0.3f));
    assert_false(app_actuator_monitor_check(&m, true, 0.3f, 0)); /* a wheel angle, then a restart */
    app_actuator_monitor_restart(&m);
    assert_false(app_actuator_monitor_check(&m, false, 0.0f, T_NS)); /* no status this cycle */
    app_actuator_monitor_follow(&m, 0.1f);
    /* the model was at rest at 0.1 rad (its gains sum to 1): a wheel there has no residual, one
     * 0.02 rad off shows exactly that (not the 0.3 rad seen before the restart) */
    assert_false(app_actuator_monitor_check(&m, true, 0.1f, 2 * T_NS));
    assert_float_equal(m.residual_rad, 0.0f, 1e-6f);
    app_actuator_monitor_follow(&m, 0.1f);
    assert_false(app_actuator_monitor_check(&m, true, 0.12f, 3 * T_NS));
    assert_float_equal(m.residual_rad, 0.02f, 1e-6f);
}

static void test_a_new_run_fills_the_whole_history_with_its_first_angle(void **state)
{
    (void)state;
    /* 15 ms: one whole period and a fraction, so the very next step reads u[k-1] and u[k-2]
     * (hist[0], hist[1]); a model whose history all holds 0.3 rad stays at 0.3 rad */
    app_actuator_monitor_t m;
    assert_true(app_actuator_monitor_init(&m, 0.015f, 0.1f, 0.01f, 0.05f, 0.3f));
    assert_int_equal(m.model.m, 1);
    assert_false(app_actuator_monitor_check(&m, true, -0.2f, 0)); /* an earlier anchor */
    app_actuator_monitor_restart(&m);
    assert_float_equal(m.residual_rad, 0.0f, 0.0f); /* not steering: nothing judged */
    assert_false(app_actuator_monitor_check(&m, true, 0.3f, T_NS));
    assert_float_equal(m.residual_rad, 0.0f, 0.0f);
    app_actuator_monitor_follow(&m, 0.3f);
    assert_false(app_actuator_monitor_check(&m, true, 0.3f, 2 * T_NS));
    assert_float_equal(m.residual_rad, 0.0f, 1e-6f);
    /* the same when steering starts from the command (no measured angle since the restart) */
    app_actuator_monitor_restart(&m);
    app_actuator_monitor_follow(&m, -0.1f);
    assert_false(app_actuator_monitor_check(&m, false, 0.0f, 3 * T_NS)); /* a late frame */
    assert_float_equal(m.residual_rad, 0.0f, 0.0f);
    assert_false(app_actuator_monitor_check(&m, true, -0.1f, 4 * T_NS));
    assert_float_equal(m.residual_rad, 0.0f, 1e-6f);
}

static void test_a_residual_of_exactly_the_tolerance_is_no_mismatch(void **state)
{
    (void)state;
    app_actuator_monitor_t m;
    assert_true(app_actuator_monitor_init(&m, 0.0f, 0.1f, 0.01f, 0.05f, 0.3f));
    assert_false(app_actuator_monitor_check(&m, true, 0.0f, 0));
    for (int k = 1; k < 100; k++) { /* the model rests at 0; the wheel sits at the tolerance */
        app_actuator_monitor_follow(&m, 0.0f);
        assert_false(app_actuator_monitor_check(&m, true, 0.05f, k * T_NS));
        assert_float_equal(m.residual_rad, 0.05f, 0.0f);
    }
}

static void test_bad_figures_are_refused(void **state)
{
    (void)state;
    app_actuator_monitor_t m;
    assert_false(app_actuator_monitor_init(&m, -0.01f, 0.1f, 0.01f, 0.05f, 0.3f));
    assert_false(app_actuator_monitor_init(&m, 0.2f, 0.1f, 0.01f, 0.05f, 0.3f));
    assert_false(app_actuator_monitor_init(&m, 0.03f, 0.0f, 0.01f, 0.05f, 0.3f));
    assert_false(app_actuator_monitor_init(&m, 0.03f, 0.1f, 0.0f, 0.05f, 0.3f));
    assert_false(app_actuator_monitor_init(&m, 0.03f, 0.1f, 0.01f, NAN, 0.3f));
    assert_false(app_actuator_monitor_init(&m, 0.03f, 0.1f, 0.01f, 0.05f, 0.0f));
    /* every figure non-finite in turn (NaN fails every comparison, ±inf only the finiteness) */
    static const float bad[] = {NAN, INFINITY, -INFINITY};
    for (size_t i = 0; i < 3; i++) {
        assert_false(app_actuator_monitor_init(&m, bad[i], 0.1f, 0.01f, 0.05f, 0.3f));
        assert_false(app_actuator_monitor_init(&m, 0.03f, bad[i], 0.01f, 0.05f, 0.3f));
        assert_false(app_actuator_monitor_init(&m, 0.03f, 0.1f, bad[i], 0.05f, 0.3f));
        assert_false(app_actuator_monitor_init(&m, 0.03f, 0.1f, 0.01f, bad[i], 0.3f));
        assert_false(app_actuator_monitor_init(&m, 0.03f, 0.1f, 0.01f, 0.05f, bad[i]));
    }
    /* the bounds themselves are figures the monitor takes */
    assert_true(app_actuator_monitor_init(&m, 0.0f, 0.1f, 0.01f, 0.05f, 0.3f));
    assert_true(app_actuator_monitor_init(&m, 0.16f, 0.1f, 0.01f, 0.05f, 0.3f));
    assert_false(app_actuator_monitor_init(&m, 0.03f, 0.1f, 0.01f, 0.0f, 0.3f));
    /* a refused monitor is left zeroed, as the header says */
    static const app_actuator_monitor_t zero;
    assert_false(app_actuator_monitor_init(&m, 0.03f, -0.1f, 0.01f, 0.05f, 0.3f));
    assert_memory_equal(&m, &zero, sizeof m);
    /* a delay beyond 16 periods is modelled as 16 whole periods (here 0.16 s at 5 ms): no
     * fractional part, so g1 = 0 and g0 = 1 − e^(−T/τ) */
    assert_true(app_actuator_monitor_init(&m, 0.16f, 0.1f, 0.005f, 0.05f, 0.3f));
    assert_int_equal(m.model.m, LAT_MAX_DELAY_STATES);
    assert_float_equal(m.model.g1, 0.0f, 0.0f);
    assert_true(fabs((double)m.model.g0 - (1.0 - exp(-0.005 / 0.1))) < 1e-7);
    assert_true(fabs((double)m.model.phi - exp(-0.005 / 0.1)) < 1e-7);
    /* 16.4 periods (82 ms at 5 ms) is beyond 16 too: its fraction is dropped, not modelled */
    assert_true(app_actuator_monitor_init(&m, 0.082f, 0.1f, 0.005f, 0.05f, 0.3f));
    assert_int_equal(m.model.m, LAT_MAX_DELAY_STATES);
    assert_float_equal(m.model.g1, 0.0f, 0.0f);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_a_healthy_eps_stays_within_a_milliradian),
        cmocka_unit_test(test_a_stuck_wheel_is_a_fault_after_the_mismatch_time),
        cmocka_unit_test(test_a_short_mismatch_or_a_missing_frame_is_no_fault),
        cmocka_unit_test(test_restart_starts_again_from_the_measured_angle),
        cmocka_unit_test(test_steering_without_a_measured_angle_starts_the_model_from_the_command),
        cmocka_unit_test(test_a_new_run_fills_the_whole_history_with_its_first_angle),
        cmocka_unit_test(test_a_residual_of_exactly_the_tolerance_is_no_mismatch),
        cmocka_unit_test(test_bad_figures_are_refused),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
