/* test_faults.c — the engagement state machine (firmware/app/faults.h). */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>

#include <cmocka.h>

#include "app_test_dbc.h"
#include "faults.h"
#include "latctl.h"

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

static void test_a_negative_hold_is_no_hold(void **state)
{
    (void)state;
    app_faults_t fm;
    app_faults_init(&fm, -5 * MS);
    assert_int_equal(fm.hold_ns, 0);
    assert_int_equal(app_faults_step(&fm, 0, true, 0), CAN_STATE_ACTIVE);
}

static void test_state_names_are_the_dbc_s(void **state)
{
    (void)state;
    test_dbc_table_t t;
    assert_true(test_dbc_table(LATCTL_LATCTL_STATUS_FRAME_ID, "STATE", &t));
    assert_int_equal(t.n, 4);
    for (size_t i = 0; i < t.n; i++) {
        assert_string_equal(latctl_state_name((can_latctl_state_t)t.value[i]), t.name[i]);
    }
    assert_string_equal(latctl_state_name((can_latctl_state_t)t.n), "?"); /* not in VAL_ */
}

static void test_fault_names_are_the_dbc_s(void **state)
{
    (void)state;
    test_dbc_table_t t;
    assert_true(test_dbc_table(LATCTL_LATCTL_STATUS_FRAME_ID, "FAULTS", &t));
    assert_int_equal(t.n, FAULT_N_BITS);
    char buf[128];
    for (size_t i = 0; i < t.n; i++) {
        unsigned bit = 0;
        while (bit < 32u && t.value[i] != 1ul << bit) {
            bit++;
        }
        assert_true(bit < FAULT_N_BITS); /* every FAULTS value is one bit */
        assert_string_equal(app_fault_bit_name(bit), t.name[i]);
        assert_string_equal(app_fault_bits_format((uint16_t)t.value[i], buf, sizeof buf),
                            t.name[i]);
    }
    assert_string_equal(app_fault_bit_name(FAULT_N_BITS), "?");
}

static void test_fault_text_joins_the_names_and_truncates_to_the_buffer(void **state)
{
    (void)state;
    char buf[128];
    assert_string_equal(app_fault_bits_format(0, buf, sizeof buf), "none");
    /* the lowest and the highest bit and one between, in bit order */
    const uint16_t mask = FAULT_TABLE_INVALID | FAULT_TX_ERROR | FAULT_INTEGRATION_TIMEOUT;
    char full[128];
    (void)snprintf(full, sizeof full, "%s|%s|%s", app_fault_bit_name(0), app_fault_bit_name(13),
                   app_fault_bit_name(15));
    assert_string_equal(app_fault_bits_format(mask, buf, sizeof buf), full);
    assert_string_equal(full, "TABLE_INVALID|TX_ERROR|INTEGRATION_TIMEOUT");
    /* every shorter buffer holds the first len - 1 characters, NUL-terminated, no more */
    for (size_t len = 1; len <= strlen(full) + 1; len++) {
        char small[128];
        memset(small, 'x', sizeof small);
        assert_ptr_equal(app_fault_bits_format(mask, small, len), small);
        assert_int_equal(strlen(small), len - 1);
        assert_memory_equal(small, full, len - 1);
        assert_int_equal(small[len], 'x'); /* nothing written beyond the buffer */
        memset(small, 'x', sizeof small);
        (void)app_fault_bits_format(0, small, len);
        assert_int_equal(strncmp(small, "none", len - 1), 0);
        assert_int_equal(strlen(small), len - 1 < 4 ? len - 1 : 4);
    }
    /* no room at all: nothing is written */
    memset(buf, 'x', sizeof buf);
    assert_ptr_equal(app_fault_bits_format(mask, buf, 0), buf);
    assert_int_equal(buf[0], 'x');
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
        cmocka_unit_test(test_a_negative_hold_is_no_hold),
        cmocka_unit_test(test_state_names_are_the_dbc_s),
        cmocka_unit_test(test_fault_names_are_the_dbc_s),
        cmocka_unit_test(test_fault_text_joins_the_names_and_truncates_to_the_buffer),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
