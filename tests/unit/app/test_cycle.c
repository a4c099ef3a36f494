/*
 * test_cycle.c — one control cycle end to end without sockets (firmware/app/cycle.h): every
 * fault gives the documented outputs. Frames in are packed by the DBC-generated codec, frames
 * out unpacked by it.
 *
 * Documented outputs (platform/linux/daemon/README.md, "Fault policy"): in the cycle a fault is
 * detected STATE = FAULT, its FAULTS bit set, ACTIVE = 0 and STEER_ANGLE = the last angle sent
 * with ACTIVE = 1; once every bit is clear, READY for exactly the hold (50 cycles at 100 Hz),
 * then ACTIVE again.
 */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include <math.h>

#include "app_test_drive.h"
#include "fault_bits.h"

static void test_outputs_from_the_first_cycle_and_engage_after_the_hold(void **state)
{
    drive_t *d = *state;
    unsigned last_cmd_counter = 15, last_status_counter = 15;
    for (int k = 0; k < DRIVE_HOLD_CYCLES + 20; k++) {
        const drive_result_t r = drive_step(d, &DRIVE_GOOD);
        assert_true(r.cmd.crc_ok && r.status.crc_ok);
        assert_int_equal(r.cmd.counter, (last_cmd_counter + 1) % 16);
        assert_int_equal(r.status.counter, (last_status_counter + 1) % 16);
        last_cmd_counter = r.cmd.counter;
        last_status_counter = r.status.counter;
        assert_int_equal(r.status.faults, 0);
        /* 0.5 m left of a straight path along +x, heading along it */
        assert_float_equal(r.status.lat_error_m, 0.5, 1.5e-3);
        assert_float_equal(r.status.heading_error_rad, 0.0, 2e-4);
        if (k < DRIVE_HOLD_CYCLES) {
            assert_int_equal(r.status.state, CAN_STATE_READY);
            assert_int_equal(r.cmd.active, 0);
            assert_float_equal(r.cmd.angle_rad, 0.0, 0.0);
        } else {
            assert_int_equal(r.status.state, CAN_STATE_ACTIVE);
            assert_int_equal(r.cmd.active, 1);
            assert_true(r.cmd.angle_rad <= 0.0); /* steer right, towards the path */
            /* the engage blend: α = 0 in the first active cycle, then + dt / blend time */
            const double alpha = (double)(k - DRIVE_HOLD_CYCLES) * 0.01 /
                                 (double)d->vf.integration.engage_blend_time_s;
            assert_true(fabs(r.engage.blend - (alpha > 1.0 ? 1.0 : alpha)) <= 0.006);
            assert_int_equal(r.engage.reason, CAN_REASON_NONE);
            if (k == DRIVE_HOLD_CYCLES + 19) {
                assert_true(r.cmd.angle_rad < -1e-3);
            }
        }
        if (k < DRIVE_HOLD_CYCLES) {
            assert_int_equal(r.engage.reason, CAN_REASON_ENGAGE_HOLD);
            assert_float_equal(r.engage.blend, 0.0, 0.0); /* not steering: no blend */
        }
    }
}

static void test_first_active_command_is_bumpless(void **state)
{
    drive_t *d = *state;
    /* the wheel is at 0.05 rad (the driver's) when latctl engages: the inactive frames echo it
     * and the first active command starts there, with no error feedback yet (α = 0) */
    d->wheel_rad = 0.05;
    drive_result_t r;
    for (int k = 0; k < DRIVE_HOLD_CYCLES; k++) {
        r = drive_step(d, &DRIVE_GOOD);
        assert_int_equal(r.cmd.active, 0);
        assert_float_equal(r.cmd.angle_rad, 0.05, 0.6e-4);
    }
    r = drive_step(d, &DRIVE_GOOD);
    const double step = (double)d->vf.vehicle.max_steer_rate_rad_s * 0.01;
    assert_int_equal(r.cmd.active, 1);
    assert_float_equal(r.engage.blend, 0.0, 0.0);
    assert_true(fabs(r.cmd.angle_rad - 0.05) <= step + 1e-4);
    /* then it moves towards the path at no more than the rate limit per cycle */
    double last = r.cmd.angle_rad;
    for (int k = 0; k < 100; k++) {
        r = drive_step(d, &DRIVE_GOOD);
        assert_int_equal(r.cmd.active, 1);
        assert_true(fabs(r.cmd.angle_rad - last) <= step + 1.5e-4);
        last = r.cmd.angle_rad;
    }
    assert_true(last < 0.05);
}

typedef struct {
    const char *name;
    drive_injection_t inj;
    uint16_t bit;
    int detect_after; /* injected samples before the bit shows (0: in the first one) */
    int inject_for;
    bool table_gone;
} fault_case_t;

static const fault_case_t CASES[] = {
    {"speed timeout", {.drop_speed = true}, FAULT_SPEED_TIMEOUT, 3, 6, false},
    {"yaw-rate timeout", {.drop_yaw = true}, FAULT_YAW_RATE_TIMEOUT, 3, 6, false},
    {"pose timeout", {.drop_pose = true}, FAULT_POSE_TIMEOUT, 3, 6, false},
    {"checksum", {.corrupt_xy = true}, FAULT_CHECKSUM_ERROR, 0, 1, false},
    {"counter skips", {.speed_counter_skip = true}, FAULT_COUNTER_ERROR, 4, 5, false},
    {"range", {.set_vx = true, .vx = 75.0}, FAULT_RANGE_ERROR, 0, 1, false},
    {"reverse", {.set_vx = true, .vx = -1.0}, FAULT_BAD_STATE, 0, 3, false},
    {"no trajectory", {.no_traj = true, .loop_faults = FAULT_NO_TRAJ}, FAULT_NO_TRAJ, 0, 3, false},
    {"stale trajectory", {.no_traj = true, .loop_faults = FAULT_TRAJ_STALE}, FAULT_TRAJ_STALE, 0, 3,
     false},
    {"bus error", {.loop_faults = FAULT_BUS_ERROR}, FAULT_BUS_ERROR, 0, 2, false},
    {"cycle overrun", {.loop_faults = FAULT_CYCLE_OVERRUN}, FAULT_CYCLE_OVERRUN, 0, 1, false},
    {"tx error", {.loop_faults = FAULT_TX_ERROR}, FAULT_TX_ERROR, 0, 1, false},
    {"table gone", {0}, FAULT_TABLE_INVALID, 0, 2, true},
};

static void run_fault_case(drive_t *d, const fault_case_t *fc)
{
    const drive_result_t before = drive_engage(d, 5);
    double held = before.cmd.angle_rad;
    if (fc->table_gone) {
        app_cycle_set_table(&d->cycle, NULL);
    }
    drive_result_t r;
    for (int i = 0; i < fc->inject_for; i++) {
        r = drive_step(d, &fc->inj);
        if (i < fc->detect_after) {
            /* not yet detectable: still steering, and the bit is not shown */
            assert_int_equal(r.cmd.active, 1);
            assert_int_equal(r.status.faults & fc->bit, 0);
            held = r.cmd.angle_rad;
        } else {
            assert_int_equal(r.status.state, CAN_STATE_FAULT);
            assert_int_equal(r.status.faults & fc->bit, fc->bit);
            assert_int_equal(r.cmd.active, 0);
            assert_float_equal(r.cmd.angle_rad, held, 0.0);
        }
    }
    if (fc->table_gone) {
        app_cycle_set_table(&d->cycle, &d->table);
    }
    /* clear: the bit may need a few good samples to go (counter score), then the hold */
    int k = 0;
    do {
        r = drive_step(d, &DRIVE_GOOD);
        assert_int_equal(r.cmd.active, 0);
        assert_float_equal(r.cmd.angle_rad, held, 0.0);
    } while (r.status.faults != 0 && ++k < 20);
    assert_int_equal(r.status.faults, 0);
    for (int i = 1; i < DRIVE_HOLD_CYCLES; i++) {
        r = drive_step(d, &DRIVE_GOOD);
        assert_int_equal(r.status.state, CAN_STATE_READY);
        assert_int_equal(r.cmd.active, 0);
    }
    r = drive_step(d, &DRIVE_GOOD);
    assert_int_equal(r.status.state, CAN_STATE_ACTIVE);
    assert_int_equal(r.cmd.active, 1);
}

static void test_each_fault_disengages_in_its_cycle_and_recovers_after_the_hold(void **state)
{
    for (size_t i = 0; i < sizeof CASES / sizeof CASES[0]; i++) {
        drive_t *d = *state;
        print_message("fault case: %s\n", CASES[i].name);
        drive_teardown(d);
        assert_true(drive_setup(d));
        run_fault_case(d, &CASES[i]);
    }
}

static void test_counter_repeat_is_discarded_and_ages_the_stream(void **state)
{
    drive_t *d = *state;
    (void)drive_engage(d, 1);
    /* the same VEHICLE_SPEED frame again and again: its data must not count as fresh */
    const test_frame_t stuck = test_vehicle_speed(10.0, 0.0, 3, false);
    drive_result_t r;
    int k = 0;
    do {
        drive_frame(d, stuck, d->k * DRIVE_T_NS);
        drive_injection_t inj = {.drop_speed = true};
        r = drive_step(d, &inj);
    } while (r.cmd.active && ++k < 10);
    assert_int_equal(k, 3); /* the 4th sample without a fresh speed times the stream out */
    assert_int_equal(r.status.faults & FAULT_SPEED_TIMEOUT, FAULT_SPEED_TIMEOUT);
}

static void test_status_names_every_fault_at_once(void **state)
{
    drive_t *d = *state;
    app_cycle_set_table(&d->cycle, NULL);
    drive_injection_t inj = {.drop_speed = true, .drop_yaw = true, .drop_pose = true,
                             .no_traj = true, .loop_faults = FAULT_NO_TRAJ | FAULT_BUS_ERROR};
    const drive_result_t r = drive_step(d, &inj);
    assert_int_equal(r.status.state, CAN_STATE_FAULT);
    assert_int_equal(r.status.faults, FAULT_TABLE_INVALID | FAULT_SPEED_TIMEOUT |
                                          FAULT_YAW_RATE_TIMEOUT | FAULT_POSE_TIMEOUT |
                                          FAULT_NO_TRAJ | FAULT_BUS_ERROR);
    assert_false(r.out.core_ran);
    static const lat_result_t none;
    assert_memory_equal(&r.out.result, &none, sizeof none);
    assert_float_equal(r.status.lat_error_m, 0.0, 0.0); /* nothing computed: sent as 0 */
}

static void test_waiting_for_first_data_is_init(void **state)
{
    drive_t *d = *state;
    drive_injection_t inj = {.drop_speed = true, .drop_yaw = true, .drop_pose = true,
                             .no_traj = true, .loop_faults = FAULT_NO_TRAJ};
    for (int k = 0; k < 5; k++) {
        const drive_result_t r = drive_step(d, &inj);
        assert_int_equal(r.status.state, CAN_STATE_INIT);
        assert_int_equal(r.cmd.active, 0);
    }
    const drive_result_t r = drive_step(d, &DRIVE_GOOD);
    assert_int_equal(r.status.state, CAN_STATE_READY);
}

static void test_no_steering_status_from_the_start_echoes_the_last_angle(void **state)
{
    drive_t *d = *state;
    d->wheel_rad = 0.05;
    const drive_injection_t no_status = {.drop_steering = true};
    drive_result_t r;
    for (int k = 0; k < 5; k++) { /* waiting for the EPS: INIT, 0 rad (no frame sent before) */
        r = drive_step(d, &no_status);
        assert_int_equal(r.status.state, CAN_STATE_INIT);
        assert_int_equal(r.status.faults, FAULT_INTEGRATION_TIMEOUT);
        assert_int_equal(r.cmd.active, 0);
        assert_float_equal(r.cmd.angle_rad, 0.0, 0.0);
    }
    r = drive_step(d, &DRIVE_GOOD); /* the EPS speaks: its angle is echoed at once */
    assert_int_equal(r.status.state, CAN_STATE_READY);
    assert_float_equal(r.cmd.angle_rad, 0.05, 0.6e-4);
}

static void test_while_not_steering_the_angle_follows_the_wheel(void **state)
{
    drive_t *d = *state;
    /* at 3 m/s (the envelope leaves these angles alone), ENGAGE off; the driver turns the
     * wheel 5 mrad per cycle, faster than latctl's own rate limit (4 mrad per cycle) */
    const drive_injection_t off = {.engage_off = true, .set_vx = true, .vx = 3.0};
    for (int k = 0; k < DRIVE_HOLD_CYCLES + 10; k++) {
        d->wheel_rad = 0.005 * (double)k;
        const drive_result_t r = drive_step(d, &off);
        assert_int_equal(r.cmd.active, 0);
        assert_true(fabs(r.cmd.angle_rad - d->wheel_rad) <= 1.0001e-4); /* one DBC step */
    }
    /* ENGAGE on: the first command starts from the wheel, not from where latctl's own rate
     * limit would have got to */
    const double wheel = d->wheel_rad;
    const drive_result_t r = drive_step(d, &(drive_injection_t){.set_vx = true, .vx = 3.0});
    assert_int_equal(r.cmd.active, 1);
    assert_true(fabs(r.cmd.angle_rad - wheel) <= 0.004 + 1e-4);
}

static void test_a_status_three_cycles_old_is_still_the_hold_angle(void **state)
{
    drive_t *d = *state;
    (void)drive_engage(d, 150);
    /* the car is suddenly right of the path: the commands ramp at the rate limit, every cycle
     * another angle; the wheel's status stops coming */
    const double measured = d->wheel_rad; /* in the last STEERING_STATUS, sent next */
    drive_result_t r = drive_step(d, &(drive_injection_t){.y_m = -1.0});
    const drive_injection_t gone = {.drop_steering = true, .y_m = -1.0};
    for (int k = 0; k < 2; k++) {
        r = drive_step(d, &gone);
        assert_int_equal(r.cmd.active, 1);
    }
    assert_true(fabs(r.cmd.angle_rad - measured) > 1e-3);
    /* 30 ms old (the timeout is more than 3 cycles) and ENGAGE off in this cycle: the echo is
     * the measured angle, not the last command; one cycle later the status is stale */
    const drive_injection_t gone_off = {.drop_steering = true, .engage_off = true, .y_m = -1.0};
    r = drive_step(d, &gone_off);
    assert_int_equal(r.cmd.active, 0);
    assert_int_equal(r.status.faults, 0);
    assert_float_equal(r.cmd.angle_rad, measured, 0.6e-4);
    r = drive_step(d, &gone_off);
    assert_int_equal(r.status.faults, FAULT_INTEGRATION_TIMEOUT);
    assert_float_equal(r.cmd.angle_rad, measured, 0.6e-4); /* the last angle sent */
}

static void test_without_a_trajectory_it_does_not_steer_even_unflagged(void **state)
{
    drive_t *d = *state;
    (void)drive_engage(d, 150);
    /* the loop hands no trajectory but (wrongly) no NO_TRAJ: the core cannot run, so the
     * cycle must not steer on a zeroed result; nor is the refusal a BAD_STATE */
    const drive_injection_t lost = {.no_traj = true};
    const drive_result_t r = drive_step(d, &lost);
    assert_false(r.out.core_ran);
    assert_int_equal(r.cmd.active, 0);
    assert_int_equal(r.status.state, CAN_STATE_READY);
    assert_int_equal(r.status.faults, 0);
    assert_int_equal(r.engage.reason, CAN_REASON_BELOW_ENGAGE_SPEED);
    const drive_injection_t flagged = {.no_traj = true, .loop_faults = FAULT_NO_TRAJ};
    assert_int_equal(drive_step(d, &flagged).status.faults, FAULT_NO_TRAJ);
}

static void test_below_the_engage_speed_is_ready_and_says_why(void **state)
{
    drive_t *d = *state;
    const drive_injection_t slow = {.set_vx = true,
                                    .vx = (double)d->vf.vehicle.engage_speed_m_s - 0.1};
    drive_result_t r;
    for (int k = 0; k < 2 * DRIVE_HOLD_CYCLES; k++) {
        r = drive_step(d, &slow);
        assert_int_equal(r.status.state, CAN_STATE_READY);
        assert_int_equal(r.status.faults, 0);
        assert_int_equal(r.cmd.active, 0);
        assert_true(r.out.core_ran); /* the errors are still computed and sent */
        assert_float_equal(r.status.lat_error_m, 0.5, 1.5e-3);
    }
    assert_int_equal(r.engage.reason, CAN_REASON_BELOW_ENGAGE_SPEED);
    r = drive_step(d, &DRIVE_GOOD); /* the hold has run meanwhile: at speed it engages */
    assert_int_equal(r.cmd.active, 1);
}

static void test_a_command_the_dbc_cannot_carry_goes_out_inactive_and_faults_the_next_cycle(
    void **state)
{
    drive_t *d = *state;
    drive_result_t r = drive_engage(d, 150);
    /* a vehicle whose limits exceed STEER_ANGLE's range (start-up refuses such a file) and
     * whose whole lateral error is fed back: 1 km off the path, the core asks beyond the DBC */
    const lat_vehicle_t kept = d->vf.vehicle;
    d->vf.vehicle.max_steer_rad = 1.5f;
    d->vf.vehicle.max_steer_rate_rad_s = 500.0f;
    d->vf.vehicle.max_feedback_lat_error_m = 1000.0f;
    const double last = r.cmd.angle_rad;
    const unsigned counter = r.cmd.counter;
    const drive_injection_t far = {.y_m = 1000.0};
    r = drive_step(d, &far);
    assert_true(fabsf(r.out.result.delta_rad) > 0.8f); /* beyond the DBC's ±0.8 rad */
    assert_int_equal(r.cmd.active, 0);                   /* refused: not sent as a command */
    assert_float_equal(r.cmd.angle_rad, last, 0.0);      /* the last frame's angle */
    assert_float_equal(r.out.sent_angle_rad, last, 1e-6);
    assert_int_equal(r.cmd.counter, (counter + 1) % 16);
    assert_true(r.cmd.crc_ok);
    assert_false(r.out.envelope_clamp);
    /* the next cycle reports it: FAULT with BAD_STATE, still not steering */
    d->vf.vehicle = kept;
    r = drive_step(d, &DRIVE_GOOD);
    assert_int_equal(r.status.state, CAN_STATE_FAULT);
    assert_int_equal(r.status.faults, FAULT_BAD_STATE);
    assert_int_equal(r.cmd.active, 0);
    assert_float_equal(r.cmd.angle_rad, last, 0.6e-4); /* the wheel stayed where it was */
    /* a carried fault is one cycle's: READY for the hold, then steering again */
    for (int k = 0; k < DRIVE_HOLD_CYCLES; k++) {
        r = drive_step(d, &DRIVE_GOOD);
        assert_int_equal(r.status.faults, 0);
        assert_int_equal(r.cmd.active, 0);
    }
    assert_int_equal(drive_step(d, &DRIVE_GOOD).cmd.active, 1);
}

static void test_figures_that_make_no_envelope_or_no_monitor_are_refused(void **state)
{
    drive_t *d = *state;
    vehicle_file_t vf = d->vf;
    vf.integration.max_lat_accel_m_s2 = 0.0f;
    assert_false(app_cycle_init(&d->cycle, &vf, &d->table, DRIVE_T_NS, DRIVE_HOLD_NS));
    vf = d->vf;
    vf.actuator_lag_s = 0.0f;
    assert_false(app_cycle_init(&d->cycle, &vf, &d->table, DRIVE_T_NS, DRIVE_HOLD_NS));
    vf = d->vf;
    vf.actuator_delay_s = 0.5f; /* beyond the monitor's 0.16 s */
    assert_false(app_cycle_init(&d->cycle, &vf, &d->table, DRIVE_T_NS, DRIVE_HOLD_NS));
    assert_true(app_cycle_init(&d->cycle, &d->vf, &d->table, DRIVE_T_NS, DRIVE_HOLD_NS));
}

/* output.c on its own: what the cycle cannot give it (it always hands a hold angle in range) */
typedef struct {
    app_frame_t cmd, status, engage;
} frames_t;

static app_output_sent_t build(app_output_t *o, const drive_t *d, const app_output_cmd_t *cmd,
                           can_latctl_engage_status_t *es, frames_t *f)
{
    const can_latctl_status_t st = {CAN_STATE_READY, 0, 0.0f, 0.0f};
    return app_output_build(o, &d->cycle.limits, cmd, &st, es, &f->cmd, &f->status, &f->engage);
}

static void test_output_keeps_the_last_angle_for_one_it_cannot_carry(void **state)
{
    drive_t *d = *state;
    app_output_t o;
    app_output_init(&o);
    can_latctl_engage_status_t es = {.reason = CAN_REASON_ENGAGE_HOLD};
    frames_t f;
    app_output_cmd_t cmd = {false, 0.0f, 0.25f, 10.0f, 0.0f};
    app_output_sent_t sent = build(&o, d, &cmd, &es, &f);
    assert_float_equal(test_unpack_steering(f.cmd.data).angle_rad, 0.25, 0.6e-4);
    const float held = sent.sent_rad;
    static const float bad[] = {NAN, INFINITY, 0.81f, -0.9f};
    for (size_t i = 0; i < 4; i++) {
        cmd.hold_rad = bad[i]; /* no hold angle, or one beyond the DBC: the previous frame's */
        sent = build(&o, d, &cmd, &es, &f);
        assert_false(sent.refused);
        assert_float_equal(sent.sent_rad, held, 0.0f);
        const test_steering_t t = test_unpack_steering(f.cmd.data);
        assert_int_equal(t.active, 0);
        assert_float_equal(t.angle_rad, 0.25, 0.6e-4);
        assert_true(t.crc_ok);
    }
    /* an active δ that cannot be encoded: ACTIVE = 0 at the previous angle, reported */
    static const float bad_delta[] = {NAN, 0.81f, -INFINITY};
    for (size_t i = 0; i < 3; i++) {
        const app_output_cmd_t active = {true, bad_delta[i], 0.0f, 10.0f, 0.0f};
        sent = build(&o, d, &active, &es, &f);
        assert_true(sent.refused);
        assert_false(sent.clamped);
        assert_float_equal(sent.sent_rad, held, 0.0f);
        assert_int_equal(test_unpack_steering(f.cmd.data).active, 0);
        assert_int_equal(o.clamp_count, 0);
    }
}

/* the measured yaw rate reaches the envelope: a step that lowers v·r is bounded by the rate
 * only (safety_envelope.h), the same step with the car driving straight by the jerk bound */
static void test_output_hands_the_yaw_rate_to_the_envelope(void **state)
{
    drive_t *d = *state;
    can_latctl_engage_status_t es = {.reason = CAN_REASON_NONE};
    frames_t f;
    static const float yaw_rad_s[] = {0.0f, 0.1f};
    for (size_t i = 0; i < 2; i++) {
        app_output_t o;
        app_output_init(&o);
        o.last_raw = 100;                       /* 0.01 rad left */
        const app_output_cmd_t cmd = {true, 0.007f, 0.0f, 30.0f, yaw_rad_s[i]}; /* 30 steps right */
        const app_output_sent_t sent = build(&o, d, &cmd, &es, &f);
        assert_int_equal(sent.clamped, i == 0);
        if (i == 0) {
            assert_true(o.last_raw > 70 && o.last_raw < 100); /* a few steps at 5 m/s³ */
        } else {
            assert_int_equal(o.last_raw, 70);
        }
    }
}

static void test_output_clamp_count_saturates_and_the_final_frame_holds(void **state)
{
    drive_t *d = *state;
    app_output_t o;
    app_output_init(&o);
    can_latctl_engage_status_t es = {.reason = CAN_REASON_NONE};
    frames_t f;
    /* 0.3 rad at 30 m/s from 0 is far beyond the envelope's step: clamped every time */
    const app_output_cmd_t cmd = {true, 0.3f, 0.0f, 30.0f, 0.0f};
    o.clamp_count = UINT32_MAX - 1u;
    for (int k = 0; k < 3; k++) {
        const app_output_sent_t sent = build(&o, d, &cmd, &es, &f);
        assert_true(sent.clamped);
        assert_int_equal(o.clamp_count, UINT32_MAX); /* never wraps to 0 */
        assert_int_equal(es.envelope_clamp_count, UINT32_MAX);
        assert_true(es.envelope_clamp);
    }
    const test_steering_t last = test_unpack_steering(f.cmd.data);
    assert_int_equal(last.active, 1);
    assert_true(last.angle_rad > 0.0 && last.angle_rad < 0.3);
    /* shutdown: ACTIVE = 0 at the last angle, the next COUNTER */
    app_frame_t final_frame;
    app_output_build_final(&o, &final_frame);
    const test_steering_t fin = test_unpack_steering(final_frame.data);
    assert_int_equal(final_frame.id, LATCTL_STEERING_CMD_FRAME_ID);
    assert_int_equal(final_frame.len, 8);
    assert_int_equal(fin.active, 0);
    assert_float_equal(fin.angle_rad, last.angle_rad, 0.0);
    assert_int_equal(fin.counter, (last.counter + 1) % 16);
    assert_true(fin.crc_ok);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        DRIVE_TEST(test_outputs_from_the_first_cycle_and_engage_after_the_hold),
        DRIVE_TEST(test_first_active_command_is_bumpless),
        DRIVE_TEST(test_each_fault_disengages_in_its_cycle_and_recovers_after_the_hold),
        DRIVE_TEST(test_counter_repeat_is_discarded_and_ages_the_stream),
        DRIVE_TEST(test_status_names_every_fault_at_once),
        DRIVE_TEST(test_waiting_for_first_data_is_init),
        DRIVE_TEST(test_no_steering_status_from_the_start_echoes_the_last_angle),
        DRIVE_TEST(test_while_not_steering_the_angle_follows_the_wheel),
        DRIVE_TEST(test_a_status_three_cycles_old_is_still_the_hold_angle),
        DRIVE_TEST(test_without_a_trajectory_it_does_not_steer_even_unflagged),
        DRIVE_TEST(test_below_the_engage_speed_is_ready_and_says_why),
        DRIVE_TEST(test_a_command_the_dbc_cannot_carry_goes_out_inactive_and_faults_the_next_cycle),
        DRIVE_TEST(test_figures_that_make_no_envelope_or_no_monitor_are_refused),
        DRIVE_TEST(test_output_keeps_the_last_angle_for_one_it_cannot_carry),
        DRIVE_TEST(test_output_hands_the_yaw_rate_to_the_envelope),
        DRIVE_TEST(test_output_clamp_count_saturates_and_the_final_frame_holds),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
