/*
 * test_engage.c — the vehicle-integration reactions of one cycle (firmware/app/cycle.h with
 * engage.h, actuator_monitor.h and the envelope), driven frame by frame as latctld's loop does;
 * frames packed and unpacked by the DBC-generated codec. Each reaction of the DBC comments and
 * platform/linux/daemon/README.md ("Engage, override and the EPS"): ENGAGE, driver override, EPS
 * states, the actuator monitor, the engage bounds, the two new timeouts, the envelope.
 */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include "app_test_dbc.h"
#include "app_test_drive.h"
#include "fault_bits.h"

#define STEP_RAD 0.004 /* max_steer_rate 0.4 rad/s × 10 ms */

/** From a fault-free cycle: not steering for the hold (ENGAGE_HOLD), then steering. */
static void hold_then_steer(drive_t *d, const drive_injection_t *inj)
{
    for (int k = 0; k < DRIVE_HOLD_CYCLES; k++) {
        const drive_result_t r = drive_step(d, inj);
        assert_int_equal(r.cmd.active, 0);
        assert_int_equal(r.engage.reason, CAN_REASON_ENGAGE_HOLD);
    }
    assert_int_equal(drive_step(d, inj).cmd.active, 1);
}

static void test_engage_off_stops_in_that_cycle_and_on_resumes_bumpless(void **state)
{
    drive_t *d = *state;
    drive_result_t r = drive_engage(d, 150);
    const drive_injection_t off = {.engage_off = true};
    for (int k = 0; k < 30; k++) {
        r = drive_step(d, &off);
        assert_int_equal(r.cmd.active, 0);
        assert_int_equal(r.status.state, CAN_STATE_READY);
        assert_int_equal(r.status.faults, 0);
        assert_int_equal(r.engage.reason, CAN_REASON_NOT_ENGAGED);
        assert_float_equal(r.cmd.angle_rad, d->wheel_rad, 0.6e-4); /* echoes the wheel */
    }
    const double wheel = d->wheel_rad;
    r = drive_step(d, &DRIVE_GOOD); /* no hold: ENGAGE = 0 is no fault */
    assert_int_equal(r.cmd.active, 1);
    assert_float_equal(r.engage.blend, 0.0, 0.0);
    assert_true(fabs(r.cmd.angle_rad - wheel) <= STEP_RAD + 1e-4);
}

static void test_driver_override_suspends_at_its_time_and_resumes_after_release(void **state)
{
    drive_t *d = *state;
    (void)drive_engage(d, 150);
    const drive_injection_t grab = {.torque_nm = 3.0};
    drive_result_t r;
    /* torque above 1.5 N·m from this cycle on: steering for 0.1 s, suspended at 0.1 s */
    for (int k = 0; k < 10; k++) {
        r = drive_step(d, &grab);
        assert_int_equal(r.cmd.active, 1);
    }
    for (int k = 0; k < 40; k++) {
        r = drive_step(d, &grab);
        assert_int_equal(r.cmd.active, 0);
        assert_int_equal(r.status.state, CAN_STATE_READY);
        assert_int_equal(r.status.faults, 0);
        assert_int_equal(r.engage.reason, CAN_REASON_DRIVER_OVERRIDE);
        assert_true(app_engage_overridden(&d->cycle.engage));
    }
    /* released: 1.0 s of torque at or below the threshold, then the bumpless engage */
    const drive_injection_t light = {.torque_nm = -1.5};
    for (int k = 0; k < 100; k++) {
        r = drive_step(d, &light);
        assert_int_equal(r.cmd.active, 0);
        assert_int_equal(r.engage.reason, CAN_REASON_DRIVER_RELEASE);
        assert_true(app_engage_overridden(&d->cycle.engage));
    }
    const double wheel = d->wheel_rad;
    r = drive_step(d, &light);
    assert_false(app_engage_overridden(&d->cycle.engage));
    assert_int_equal(r.cmd.active, 1);
    assert_float_equal(r.engage.blend, 0.0, 0.0);
    assert_true(fabs(r.cmd.angle_rad - wheel) <= STEP_RAD + 1e-4);
}

static void test_a_short_grab_or_light_hands_do_not_override(void **state)
{
    drive_t *d = *state;
    (void)drive_engage(d, 150);
    const drive_injection_t grab = {.torque_nm = -4.0}, light = {.torque_nm = 1.4};
    for (int k = 0; k < 9; k++) {
        assert_int_equal(drive_step(d, &grab).cmd.active, 1);
    }
    for (int k = 0; k < 300; k++) {
        assert_int_equal(drive_step(d, &light).cmd.active, 1);
    }
}

static void test_eps_temp_fault_disengages_and_engages_again_once_clear(void **state)
{
    drive_t *d = *state;
    (void)drive_engage(d, 150);
    const drive_injection_t temp = {.set_eps = true, .eps = CAN_EPS_TEMP_FAULT};
    drive_result_t r;
    for (int k = 0; k < 20; k++) {
        r = drive_step(d, &temp);
        assert_int_equal(r.cmd.active, 0);
        assert_int_equal(r.status.state, CAN_STATE_FAULT);
        assert_int_equal(r.status.faults, FAULT_EPS_FAULT);
        assert_int_equal(r.engage.reason, CAN_REASON_EPS_TEMP_FAULT);
    }
    hold_then_steer(d, &DRIVE_GOOD);
}

static void test_eps_perm_fault_never_engages_again(void **state)
{
    drive_t *d = *state;
    (void)drive_engage(d, 150);
    const drive_injection_t perm = {.set_eps = true, .eps = CAN_EPS_PERM_FAULT};
    drive_result_t r = drive_step(d, &perm);
    assert_int_equal(r.cmd.active, 0);
    for (int k = 0; k < 300; k++) {
        r = drive_step(d, &DRIVE_GOOD);
        assert_int_equal(r.cmd.active, 0);
        assert_int_equal(r.status.faults & FAULT_EPS_FAULT, FAULT_EPS_FAULT);
        assert_int_equal(r.engage.reason, CAN_REASON_EPS_PERM_FAULT);
    }
}

static void test_eps_not_ready_waits_without_a_fault(void **state)
{
    drive_t *d = *state;
    const drive_injection_t nr = {.set_eps = true, .eps = CAN_EPS_NOT_READY};
    drive_result_t r;
    for (int k = 0; k < 100; k++) {
        r = drive_step(d, &nr);
        assert_int_equal(r.cmd.active, 0);
        assert_int_equal(r.status.faults, 0);
    }
    assert_int_equal(r.engage.reason, CAN_REASON_EPS_NOT_READY);
    assert_int_equal(drive_step(d, &DRIVE_GOOD).cmd.active, 1); /* the hold ran meanwhile */
}

static void test_actuator_mismatch_latches_until_engage_is_switched_off(void **state)
{
    drive_t *d = *state;
    (void)drive_engage(d, 150);
    /* the wheel sticks 0.1 rad away from what is commanded */
    d->wheel_rad += 0.1;
    const drive_injection_t stuck = {.stuck = true};
    drive_result_t r;
    int active = 0;
    for (int k = 0; k < 60; k++) {
        r = drive_step(d, &stuck);
        active += r.cmd.active ? 1 : 0;
    }
    /* mismatch from the first stuck sample on: the fault at 0.3 s, i.e. the 31st cycle */
    assert_int_equal(active, 30);
    assert_int_equal(r.status.faults, FAULT_EPS_FAULT);
    assert_int_equal(r.engage.reason, CAN_REASON_ACTUATOR_MISMATCH);
    assert_true(fabs(r.engage.residual_rad) < 1e-9); /* not steering: no residual judged */
    for (int k = 0; k < 100; k++) { /* the wheel works again, but the fault stays latched */
        r = drive_step(d, &DRIVE_GOOD);
        assert_int_equal(r.cmd.active, 0);
        assert_int_equal(r.engage.reason, CAN_REASON_ACTUATOR_MISMATCH);
    }
    const drive_injection_t off = {.engage_off = true};
    r = drive_step(d, &off);
    assert_int_equal(r.engage.reason, CAN_REASON_NOT_ENGAGED);
    assert_int_equal(r.status.faults, 0);
    r = drive_step(d, &DRIVE_GOOD); /* a fault-free cycle starts the hold again */
    for (int k = 0; k < DRIVE_HOLD_CYCLES && !r.cmd.active; k++) {
        r = drive_step(d, &DRIVE_GOOD);
    }
    assert_int_equal(r.cmd.active, 1);
}

static void test_engage_is_refused_while_the_error_is_large_but_never_dropped_for_it(void **state)
{
    drive_t *d = *state;
    /* 0.1 m beyond the vehicle file's bound (the drive runs 0.5 m left of the path) */
    const drive_injection_t far = {
        .y_m = (double)d->vf.integration.engage_max_lat_error_m - 0.5 + 0.1};
    drive_result_t r;
    for (int k = 0; k < 100; k++) {
        r = drive_step(d, &far);
        assert_int_equal(r.cmd.active, 0);
        assert_int_equal(r.status.faults, 0);
    }
    assert_int_equal(r.engage.reason, CAN_REASON_ERROR_TOO_LARGE);
    r = drive_step(d, &DRIVE_GOOD); /* 0.5 m: allowed */
    assert_int_equal(r.cmd.active, 1);
    for (int k = 0; k < 100; k++) { /* once steering a large error does not stop it */
        assert_int_equal(drive_step(d, &far).cmd.active, 1);
    }
}

static void test_the_two_new_timeouts(void **state)
{
    static const drive_injection_t drops[] = {{.drop_steering = true}, {.drop_adas = true}};
    for (size_t i = 0; i < 2; i++) {
        drive_t *d = *state;
        drive_teardown(d);
        assert_true(drive_setup(d));
        (void)drive_engage(d, 150);
        const double held = d->wheel_rad;
        drive_result_t r;
        for (int k = 0; k < 3; k++) { /* three cycles old is still fresh */
            r = drive_step(d, &drops[i]);
            assert_int_equal(r.cmd.active, 1);
        }
        const double last = r.cmd.angle_rad;
        for (int k = 0; k < 5; k++) {
            r = drive_step(d, &drops[i]);
            assert_int_equal(r.cmd.active, 0);
            assert_int_equal(r.status.state, CAN_STATE_FAULT);
            assert_int_equal(r.status.faults, FAULT_INTEGRATION_TIMEOUT);
            assert_int_equal(r.engage.reason, CAN_REASON_FAULT);
            /* ADAS_REQUEST missing: the wheel's angle; STEERING_STATUS missing: the last sent */
            const double expect = i == 0 ? last : d->wheel_rad;
            assert_true(fabs(r.cmd.angle_rad - expect) <= 0.6e-4);
        }
        (void)held;
    }
}

static void test_eps_temp_fault_with_its_status_gone_is_a_fault_of_the_status(void **state)
{
    drive_t *d = *state;
    (void)drive_engage(d, 150);
    const drive_injection_t temp = {.set_eps = true, .eps = CAN_EPS_TEMP_FAULT};
    drive_result_t r = drive_step(d, &temp);
    assert_int_equal(r.engage.reason, CAN_REASON_EPS_TEMP_FAULT);
    /* the STEERING_STATUS stops: once it is stale its TEMP_FAULT is no news, the timeout is */
    const drive_injection_t gone = {.drop_steering = true};
    for (int k = 0; k < 3; k++) {
        r = drive_step(d, &gone);
        assert_int_equal(r.engage.reason, CAN_REASON_EPS_TEMP_FAULT);
    }
    for (int k = 0; k < 5; k++) {
        r = drive_step(d, &gone);
        assert_int_equal(r.cmd.active, 0);
        assert_int_equal(r.status.faults, FAULT_EPS_FAULT | FAULT_INTEGRATION_TIMEOUT);
        assert_int_equal(r.engage.reason, CAN_REASON_FAULT);
    }
}

static void test_an_eps_that_is_ready_but_not_yet_active_may_be_engaged(void **state)
{
    drive_t *d = *state;
    const drive_injection_t ready = {.set_eps = true, .eps = CAN_EPS_READY};
    hold_then_steer(d, &ready);
}

static void test_engage_is_refused_while_the_heading_error_is_large(void **state)
{
    drive_t *d = *state;
    /* 0.05 rad beyond the vehicle file's bound, either way */
    const double bound = (double)d->vf.integration.engage_max_heading_error_rad;
    for (int side = -1; side <= 1; side += 2) {
        const drive_injection_t askew = {.heading_rad = side * (bound + 0.05)};
        drive_result_t r;
        for (int k = 0; k < 2 * DRIVE_HOLD_CYCLES; k++) {
            r = drive_step(d, &askew);
            assert_int_equal(r.cmd.active, 0);
            assert_int_equal(r.status.faults, 0);
        }
        assert_int_equal(r.engage.reason, CAN_REASON_ERROR_TOO_LARGE);
        assert_true(fabs(r.status.heading_error_rad) > bound);
    }
    const drive_injection_t within = {.heading_rad = bound - 0.05};
    assert_int_equal(drive_step(d, &within).cmd.active, 1);
}

static void test_no_blend_time_steers_with_the_whole_error_after_the_first_cycle(void **state)
{
    drive_t *d = *state;
    d->vf.integration.engage_blend_time_s = 0.0f;
    assert_true(app_cycle_init(&d->cycle, &d->vf, &d->table, DRIVE_T_NS, DRIVE_HOLD_NS));
    drive_result_t r = drive_engage(d, 1);
    assert_float_equal(r.out.blend, 0.0f, 0.0f); /* the first active cycle: α = 0 */
    for (int k = 0; k < 5; k++) {
        r = drive_step(d, &DRIVE_GOOD);
        assert_int_equal(r.cmd.active, 1);
        assert_float_equal(r.out.blend, 1.0f, 0.0f);
        assert_float_equal(r.engage.blend, 1.0, 0.0);
    }
}

/* engage.h on its own, for what the cycle never hands it */
static const app_engage_params_t PARAMS = {0.5f, 1.0f, 0.2f, 1.5f, 100000000, 1000000000};

static void test_unknown_errors_never_allow_engaging(void **state)
{
    (void)state;
    app_engage_t e;
    app_engage_init(&e, &PARAMS);
    app_engage_inputs_t in = {true, CAN_EPS_ACTIVE, 0.0f, false, 0.0f, 0.0f};
    (void)app_engage_update(&e, &in, 0);
    assert_false(app_engage_allowed(&e, &in, false)); /* the core did not run: no errors to judge */
    assert_true(app_engage_allowed(&e, &in, true));   /* steering goes on without them */
    in.errors_known = true;
    assert_true(app_engage_allowed(&e, &in, false));
}

static void test_errors_at_the_bounds_may_engage_beyond_them_not(void **state)
{
    (void)state;
    app_engage_t e;
    app_engage_init(&e, &PARAMS);
    app_engage_inputs_t in = {true, CAN_EPS_ACTIVE, 0.0f, true, PARAMS.max_lat_error_m,
                          -PARAMS.max_heading_error_rad};
    (void)app_engage_update(&e, &in, 0);
    assert_true(app_engage_allowed(&e, &in, false)); /* |e| ≤ the bound */
    in.e_d_m = nextafterf(PARAMS.max_lat_error_m, 2.0f);
    assert_false(app_engage_allowed(&e, &in, false));
    in.e_d_m = -PARAMS.max_lat_error_m;
    in.e_phi_rad = nextafterf(PARAMS.max_heading_error_rad, 1.0f);
    assert_false(app_engage_allowed(&e, &in, false));
}

static void test_the_blend_never_runs_before_the_engage(void **state)
{
    (void)state;
    app_engage_t e;
    app_engage_init(&e, &PARAMS);
    app_engage_note_state(&e, CAN_STATE_ACTIVE, 1000000000);
    assert_float_equal(app_engage_blend_factor(&e, 1000000000), 0.0f, 0.0f);
    assert_float_equal(app_engage_blend_factor(&e, 1250000000), 0.5f, 1e-6f);
    assert_float_equal(app_engage_blend_factor(&e, 2000000000), 1.0f, 0.0f);
    /* a clock that stepped back: α = 0, not an extrapolation below it */
    assert_float_equal(app_engage_blend_factor(&e, 900000000), 0.0f, 0.0f);
    /* no blend time: α = 1 from the engage instant on (no 0/0) */
    app_engage_params_t none = PARAMS;
    none.blend_time_s = 0.0f;
    app_engage_init(&e, &none);
    app_engage_note_state(&e, CAN_STATE_ACTIVE, 1000000000);
    const float alpha = app_engage_blend_factor(&e, 1000000000);
    assert_true(alpha >= 1.0f && alpha <= 1.0f); /* exactly 1 (a NaN fails both) */
}

static void test_reason_names_are_the_dbc_s(void **state)
{
    (void)state;
    test_dbc_table_t t;
    assert_true(test_dbc_table(LATCTL_LATCTL_ENGAGE_STATUS_FRAME_ID, "INACTIVE_REASON", &t));
    assert_int_equal(t.n, 13);
    for (size_t i = 0; i < t.n; i++) {
        assert_string_equal(app_engage_reason_name((can_inactive_reason_t)t.value[i]), t.name[i]);
    }
    assert_string_equal(app_engage_reason_name((can_inactive_reason_t)t.n), "?"); /* not in VAL_ */
}

/* The envelope's bound in this test's own words: steady-state a_y = v²·δ/(L + K·v²). */
static double lat_accel(const drive_t *d, double v, double delta)
{
    const lat_vehicle_t *p = &d->vf.vehicle;
    const double a = (double)p->a_m, b = (double)p->b_m, l = a + b;
    const double k = (double)p->m_kg / l * (b / -(double)p->cf_n_rad - a / -(double)p->cr_n_rad);
    return v * v * delta / (l + k * v * v);
}

static void test_envelope_bounds_every_active_command_at_30_m_s(void **state)
{
    drive_t *d = *state;
    const vehicle_integration_t *vi = &d->vf.integration;
    drive_injection_t fast = {.set_vx = true, .vx = 30.0};
    (void)drive_engage(d, 1); /* at 10 m/s */
    drive_result_t r = drive_step(d, &fast);
    double last = r.cmd.angle_rad;
    unsigned clamps = 0, last_count = r.engage.clamp_count;
    for (int k = 0; k < 300; k++) {
        fast.y_m = k < 150 ? 2.0 : -2.0; /* the pose jumps 2 m left, then 4 m right */
        r = drive_step(d, &fast);
        assert_int_equal(r.cmd.active, 1);
        const double ay = lat_accel(d, 30.0, r.cmd.angle_rad);
        const double jerk = (ay - lat_accel(d, 30.0, last)) / 0.01;
        assert_true(fabs(ay) <= (double)vi->max_lat_accel_m_s2 + 1e-4);
        assert_true(fabs(jerk) <= (double)vi->max_lat_jerk_m_s3 + 1e-3);
        clamps += r.engage.clamp;
        assert_int_equal(r.engage.clamp_count, last_count + r.engage.clamp);
        last_count = r.engage.clamp_count;
        last = r.cmd.angle_rad;
    }
    assert_true(clamps > 10); /* the controller asked for more than ISO allows */
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        DRIVE_TEST(test_engage_off_stops_in_that_cycle_and_on_resumes_bumpless),
        DRIVE_TEST(test_driver_override_suspends_at_its_time_and_resumes_after_release),
        DRIVE_TEST(test_a_short_grab_or_light_hands_do_not_override),
        DRIVE_TEST(test_eps_temp_fault_disengages_and_engages_again_once_clear),
        DRIVE_TEST(test_eps_perm_fault_never_engages_again),
        DRIVE_TEST(test_eps_not_ready_waits_without_a_fault),
        DRIVE_TEST(test_actuator_mismatch_latches_until_engage_is_switched_off),
        DRIVE_TEST(test_engage_is_refused_while_the_error_is_large_but_never_dropped_for_it),
        DRIVE_TEST(test_the_two_new_timeouts),
        DRIVE_TEST(test_envelope_bounds_every_active_command_at_30_m_s),
        DRIVE_TEST(test_eps_temp_fault_with_its_status_gone_is_a_fault_of_the_status),
        DRIVE_TEST(test_an_eps_that_is_ready_but_not_yet_active_may_be_engaged),
        DRIVE_TEST(test_engage_is_refused_while_the_heading_error_is_large),
        DRIVE_TEST(test_no_blend_time_steers_with_the_whole_error_after_the_first_cycle),
        cmocka_unit_test(test_unknown_errors_never_allow_engaging),
        cmocka_unit_test(test_errors_at_the_bounds_may_engage_beyond_them_not),
        cmocka_unit_test(test_the_blend_never_runs_before_the_engage),
        cmocka_unit_test(test_reason_names_are_the_dbc_s),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
