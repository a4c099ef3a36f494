/* test_faults.c — the engagement state machine (firmware/app/faults.h). */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include "faults.h"

#define MS 1000000ll
#define HOLD (500 * MS)
#define T (10 * MS)

static void test_waiting_for_first_data_stays_init(void **state)
{
    (void)state;
    app_faults_t fm;
    app_faults_init(&fm, HOLD);
    assert_int_equal(fm.state, CAN_STATE_INIT);
    for (int k = 0; k < 100; k++) {
        assert_int_equal(app_faults_step(&fm, FAULT_WAITING_MASK, true, k * T), CAN_STATE_INIT);
        assert_int_equal(app_faults_step(&fm, FAULT_NO_TRAJ, true, k * T), CAN_STATE_INIT);
    }
}

static void test_other_fault_in_init_is_fault_and_init_never_returns(void **state)
{
    (void)state;
    app_faults_t fm;
    app_faults_init(&fm, HOLD);
    assert_int_equal(app_faults_step(&fm, FAULT_NO_TRAJ | FAULT_CHECKSUM_ERROR, true, 0),
                     CAN_STATE_FAULT);
    /* waiting-only faults after having left INIT are faults like any other */
    assert_int_equal(app_faults_step(&fm, FAULT_SPEED_TIMEOUT, true, T), CAN_STATE_FAULT);
    assert_int_equal(app_faults_step(&fm, 0, true, 2 * T), CAN_STATE_READY);
    assert_int_equal(app_faults_step(&fm, FAULT_NO_TRAJ, true, 3 * T), CAN_STATE_FAULT);
}

static void test_engages_exactly_after_the_hold(void **state)
{
    (void)state;
    app_faults_t fm;
    app_faults_init(&fm, HOLD);
    const int64_t t0 = 7 * T;
    assert_int_equal(app_faults_step(&fm, 0, true, t0), CAN_STATE_READY);
    assert_int_equal(app_faults_step(&fm, 0, true, t0 + HOLD - 1), CAN_STATE_READY);
    assert_int_equal(app_faults_step(&fm, 0, true, t0 + HOLD), CAN_STATE_ACTIVE);
    assert_int_equal(app_faults_step(&fm, 0, true, t0 + HOLD + T), CAN_STATE_ACTIVE);
}

static void test_every_blocking_bit_disengages_in_the_same_step(void **state)
{
    (void)state;
    for (unsigned bit = 0; bit < FAULT_N_BITS; bit++) {
        const uint16_t mask = (uint16_t)(1u << bit);
        app_faults_t fm;
        app_faults_init(&fm, HOLD);
        (void)app_faults_step(&fm, 0, true, 0);
        assert_int_equal(app_faults_step(&fm, 0, true, HOLD), CAN_STATE_ACTIVE);
        const can_latctl_state_t want =
            (mask & FAULT_ADVISORY_MASK) != 0 ? CAN_STATE_ACTIVE : CAN_STATE_FAULT;
        assert_int_equal(app_faults_step(&fm, mask, true, HOLD + T), want);
    }
}

static void test_recovery_needs_the_whole_hold_again(void **state)
{
    (void)state;
    app_faults_t fm;
    app_faults_init(&fm, HOLD);
    (void)app_faults_step(&fm, 0, true, 0);
    assert_int_equal(app_faults_step(&fm, 0, true, HOLD), CAN_STATE_ACTIVE);
    const int64_t tf = HOLD + 5 * T;
    assert_int_equal(app_faults_step(&fm, FAULT_RANGE_ERROR, true, tf), CAN_STATE_FAULT);
    const int64_t t1 = tf + T; /* first good cycle after the fault */
    for (int64_t t = t1; t < t1 + HOLD; t += T) {
        assert_int_equal(app_faults_step(&fm, 0, true, t), CAN_STATE_READY);
    }
    /* a fault inside the hold restarts it */
    assert_int_equal(app_faults_step(&fm, FAULT_TX_ERROR, true, t1 + HOLD - T), CAN_STATE_FAULT);
    assert_int_equal(app_faults_step(&fm, 0, true, t1 + HOLD), CAN_STATE_READY);
    assert_int_equal(app_faults_step(&fm, 0, true, t1 + 2 * HOLD - T), CAN_STATE_READY);
    assert_int_equal(app_faults_step(&fm, 0, true, t1 + 2 * HOLD), CAN_STATE_ACTIVE);
}

static void test_below_engage_speed_is_ready_not_fault(void **state)
{
    (void)state;
    app_faults_t fm;
    app_faults_init(&fm, HOLD);
    (void)app_faults_step(&fm, 0, false, 0);
    assert_int_equal(app_faults_step(&fm, 0, false, 2 * HOLD), CAN_STATE_READY);
    assert_int_equal(app_faults_step(&fm, 0, true, 2 * HOLD + T), CAN_STATE_ACTIVE);
    assert_int_equal(app_faults_step(&fm, 0, false, 2 * HOLD + 2 * T), CAN_STATE_READY);
    /* speed back up: the inputs stayed good, so no new hold */
    assert_int_equal(app_faults_step(&fm, 0, true, 2 * HOLD + 3 * T), CAN_STATE_ACTIVE);
}

static void test_advisory_traj_invalid_alone_does_not_block(void **state)
{
    (void)state;
    app_faults_t fm;
    app_faults_init(&fm, HOLD);
    (void)app_faults_step(&fm, FAULT_TRAJ_INVALID, true, 0);
    assert_int_equal(app_faults_step(&fm, FAULT_TRAJ_INVALID, true, HOLD), CAN_STATE_ACTIVE);
    assert_int_equal(app_faults_step(&fm, FAULT_TRAJ_INVALID | FAULT_TRAJ_STALE, true, HOLD + T),
                     CAN_STATE_FAULT);
}

static void test_zero_hold_engages_on_the_first_good_cycle(void **state)
{
    (void)state;
    app_faults_t fm;
    app_faults_init(&fm, 0);
    assert_int_equal(app_faults_step(&fm, 0, true, 0), CAN_STATE_ACTIVE);
}

static void test_state_names(void **state)
{
    (void)state;
    assert_string_equal(latctl_state_name(CAN_STATE_INIT), "INIT");
    assert_string_equal(latctl_state_name(CAN_STATE_READY), "READY");
    assert_string_equal(latctl_state_name(CAN_STATE_ACTIVE), "ACTIVE");
    assert_string_equal(latctl_state_name(CAN_STATE_FAULT), "FAULT");
    char buf[128];
    assert_string_equal(app_fault_bits_format(0, buf, sizeof buf), "none");
    assert_string_equal(app_fault_bits_format(FAULT_TABLE_INVALID | FAULT_TX_ERROR, buf,
                                              sizeof buf), "TABLE_INVALID|TX_ERROR");
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_waiting_for_first_data_stays_init),
        cmocka_unit_test(test_other_fault_in_init_is_fault_and_init_never_returns),
        cmocka_unit_test(test_engages_exactly_after_the_hold),
        cmocka_unit_test(test_every_blocking_bit_disengages_in_the_same_step),
        cmocka_unit_test(test_recovery_needs_the_whole_hold_again),
        cmocka_unit_test(test_below_engage_speed_is_ready_not_fault),
        cmocka_unit_test(test_advisory_traj_invalid_alone_does_not_block),
        cmocka_unit_test(test_zero_hold_engages_on_the_first_good_cycle),
        cmocka_unit_test(test_state_names),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
