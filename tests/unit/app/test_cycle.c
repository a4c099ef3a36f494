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

static int setup(void **state)
{
    drive_t *d = malloc(sizeof *d);
    if (d == NULL || !drive_setup(d)) {
        free(d);
        return -1;
    }
    *state = d;
    return 0;
}

static int teardown(void **state)
{
    drive_teardown(*state);
    free(*state);
    return 0;
}

static const drive_injection_t GOOD = {0};

/** Drive good samples until ACTIVE has lasted `active_cycles`; returns the last result. */
static drive_result_t engage(drive_t *d, int active_cycles)
{
    drive_result_t r;
    int active = 0;
    for (int k = 0; k < 500 && active < active_cycles; k++) {
        r = drive_step(d, &GOOD);
        active = r.cmd.active ? active + 1 : 0;
    }
    assert_int_equal(active, active_cycles);
    return r;
}

static void test_outputs_from_the_first_cycle_and_engage_after_the_hold(void **state)
{
    drive_t *d = *state;
    unsigned last_cmd_counter = 15, last_status_counter = 15;
    for (int k = 0; k < DRIVE_HOLD_CYCLES + 20; k++) {
        const drive_result_t r = drive_step(d, &GOOD);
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
        r = drive_step(d, &GOOD);
        assert_int_equal(r.cmd.active, 0);
        assert_float_equal(r.cmd.angle_rad, 0.05, 0.6e-4);
    }
    r = drive_step(d, &GOOD);
    const double step = (double)d->vf.vehicle.max_steer_rate_rad_s * 0.01;
    assert_int_equal(r.cmd.active, 1);
    assert_float_equal(r.engage.blend, 0.0, 0.0);
    assert_true(fabs(r.cmd.angle_rad - 0.05) <= step + 1e-4);
    /* then it moves towards the path at no more than the rate limit per cycle */
    double last = r.cmd.angle_rad;
    for (int k = 0; k < 100; k++) {
        r = drive_step(d, &GOOD);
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
    const drive_result_t before = engage(d, 5);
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
        r = drive_step(d, &GOOD);
        assert_int_equal(r.cmd.active, 0);
        assert_float_equal(r.cmd.angle_rad, held, 0.0);
    } while (r.status.faults != 0 && ++k < 20);
    assert_int_equal(r.status.faults, 0);
    for (int i = 1; i < DRIVE_HOLD_CYCLES; i++) {
        r = drive_step(d, &GOOD);
        assert_int_equal(r.status.state, CAN_STATE_READY);
        assert_int_equal(r.cmd.active, 0);
    }
    r = drive_step(d, &GOOD);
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
    (void)engage(d, 1);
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
    const drive_result_t r = drive_step(d, &GOOD);
    assert_int_equal(r.status.state, CAN_STATE_READY);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test_setup_teardown(test_outputs_from_the_first_cycle_and_engage_after_the_hold,
                                        setup, teardown),
        cmocka_unit_test_setup_teardown(test_first_active_command_is_bumpless, setup, teardown),
        cmocka_unit_test_setup_teardown(
            test_each_fault_disengages_in_its_cycle_and_recovers_after_the_hold, setup, teardown),
        cmocka_unit_test_setup_teardown(test_counter_repeat_is_discarded_and_ages_the_stream,
                                        setup, teardown),
        cmocka_unit_test_setup_teardown(test_status_names_every_fault_at_once, setup, teardown),
        cmocka_unit_test_setup_teardown(test_waiting_for_first_data_is_init, setup, teardown),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
