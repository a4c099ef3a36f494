/* test_can_counter.c — the COUNTER policy of can_counter.h, case by case. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include "can_counter.h"

/* Feed `n` counters and return the last result. */
static can_counter_result_t feed(can_counter_rx_t *rx, const uint8_t *counters, size_t n)
{
    can_counter_result_t last = CAN_COUNTER_INVALID;
    for (size_t i = 0; i < n; ++i) {
        last = can_counter_rx_check(rx, counters[i]);
    }
    return last;
}

static void first_frame_is_accepted_then_plus_one_mod_16(void **state)
{
    (void)state;
    can_counter_rx_t rx = {0};
    assert_int_equal(can_counter_rx_check(&rx, 14), CAN_COUNTER_FIRST);
    assert_int_equal(can_counter_rx_check(&rx, 15), CAN_COUNTER_OK);
    assert_int_equal(can_counter_rx_check(&rx, 0), CAN_COUNTER_OK);
    assert_int_equal(can_counter_rx_check(&rx, 1), CAN_COUNTER_OK);
    assert_int_equal(rx.errors_total, 0);
    assert_false(can_counter_rx_faulted(&rx));
}

static void repeat_is_discarded_skip_is_used_both_are_errors(void **state)
{
    (void)state;
    can_counter_rx_t rx = {0};
    (void)can_counter_rx_check(&rx, 3);
    const can_counter_result_t repeat = can_counter_rx_check(&rx, 3);
    assert_int_equal(repeat, CAN_COUNTER_REPEAT);
    assert_false(can_counter_result_usable(repeat));
    const can_counter_result_t skip = can_counter_rx_check(&rx, 6);
    assert_int_equal(skip, CAN_COUNTER_SKIP);
    assert_true(can_counter_result_usable(skip));
    /* The received value is the new reference: one lost frame is one error. */
    assert_int_equal(can_counter_rx_check(&rx, 7), CAN_COUNTER_OK);
    assert_int_equal(rx.errors_total, 2);
    /* A skip across the wrap: 15 -> 1 (0 lost). */
    const uint8_t wrap[] = {14, 15};
    (void)feed(&rx, wrap, sizeof wrap);
    assert_int_equal(can_counter_rx_check(&rx, 1), CAN_COUNTER_SKIP);
}

static void late_frame_is_discarded_and_keeps_the_newer_reference(void **state)
{
    (void)state;
    can_counter_rx_t rx = {0};
    const uint8_t run[] = {0, 1, 2};
    (void)feed(&rx, run, sizeof run);
    const can_counter_result_t late = can_counter_rx_check(&rx, 1); /* 2 then 1: reordered */
    assert_int_equal(late, CAN_COUNTER_LATE);
    assert_false(can_counter_result_usable(late));
    assert_int_equal(rx.errors_total, 1);
    assert_int_equal(can_counter_rx_check(&rx, 3), CAN_COUNTER_OK); /* 2 is still the last */
    (void)can_counter_rx_check(&rx, 15); /* a skip; then 14 is late across the wrap */
    assert_int_equal(can_counter_rx_check(&rx, 14), CAN_COUNTER_LATE);
    assert_string_equal(can_counter_result_name(CAN_COUNTER_LATE), "LATE");
}

static void value_above_15_is_invalid_and_keeps_the_reference(void **state)
{
    (void)state;
    can_counter_rx_t rx = {0};
    assert_int_equal(can_counter_rx_check(&rx, 16), CAN_COUNTER_INVALID);
    assert_false(can_counter_result_usable(CAN_COUNTER_INVALID));
    assert_int_equal(can_counter_rx_check(&rx, 4), CAN_COUNTER_FIRST);
    assert_int_equal(can_counter_rx_check(&rx, 200), CAN_COUNTER_INVALID);
    assert_int_equal(can_counter_rx_check(&rx, 5), CAN_COUNTER_OK);
    assert_int_equal(rx.errors_total, 2);
}

static void five_errors_in_a_row_fault_four_do_not(void **state)
{
    (void)state;
    can_counter_rx_t rx = {0};
    (void)can_counter_rx_check(&rx, 0);
    for (unsigned i = 1; i < CAN_COUNTER_FAULT_SCORE; ++i) {
        assert_int_equal(can_counter_rx_check(&rx, 0), CAN_COUNTER_REPEAT);
        assert_false(can_counter_rx_faulted(&rx));
    }
    assert_int_equal(can_counter_rx_check(&rx, 0), CAN_COUNTER_REPEAT);
    assert_true(can_counter_rx_faulted(&rx));
}

static void fault_clears_after_five_good_frames(void **state)
{
    (void)state;
    can_counter_rx_t rx = {0};
    const uint8_t bad[] = {0, 5, 10, 15, 4, 9}; /* FIRST then five skips */
    (void)feed(&rx, bad, sizeof bad);
    assert_true(can_counter_rx_faulted(&rx));
    uint8_t c = 9;
    for (unsigned i = 1; i < CAN_COUNTER_FAULT_SCORE; ++i) {
        c = can_counter_next(c);
        assert_int_equal(can_counter_rx_check(&rx, c), CAN_COUNTER_OK);
        assert_true(can_counter_rx_faulted(&rx));
    }
    c = can_counter_next(c);
    assert_int_equal(can_counter_rx_check(&rx, c), CAN_COUNTER_OK);
    assert_false(can_counter_rx_faulted(&rx));
}

static void one_error_in_two_never_faults_two_in_three_does(void **state)
{
    (void)state;
    can_counter_rx_t rx = {0};
    uint8_t c = 0;
    (void)can_counter_rx_check(&rx, c);
    for (unsigned i = 0; i < 100; ++i) {
        (void)can_counter_rx_check(&rx, c); /* repeat */
        c = can_counter_next(c);
        (void)can_counter_rx_check(&rx, c); /* ok */
        assert_false(can_counter_rx_faulted(&rx));
    }
    can_counter_rx_t rx2 = {0};
    (void)can_counter_rx_check(&rx2, c);
    bool faulted = false;
    for (unsigned i = 0; i < 10 && !faulted; ++i) {
        (void)can_counter_rx_check(&rx2, c); /* repeat */
        (void)can_counter_rx_check(&rx2, c); /* repeat */
        c = can_counter_next(c);
        (void)can_counter_rx_check(&rx2, c); /* ok */
        faulted = can_counter_rx_faulted(&rx2);
    }
    assert_true(faulted);
}

static void resync_forgets_the_value_but_keeps_the_fault_reset_clears_all(void **state)
{
    (void)state;
    can_counter_rx_t rx = {0};
    const uint8_t bad[] = {0, 0, 0, 0, 0, 0};
    (void)feed(&rx, bad, sizeof bad);
    assert_true(can_counter_rx_faulted(&rx));
    can_counter_rx_resync(&rx);
    assert_int_equal(can_counter_rx_check(&rx, 9), CAN_COUNTER_FIRST);
    assert_true(can_counter_rx_faulted(&rx));
    can_counter_rx_reset(&rx);
    assert_false(can_counter_rx_faulted(&rx));
    assert_int_equal(rx.errors_total, 0);
    assert_int_equal(can_counter_rx_check(&rx, 9), CAN_COUNTER_FIRST);
}

static void next_and_names(void **state)
{
    (void)state;
    assert_int_equal(can_counter_next(0), 1);
    assert_int_equal(can_counter_next(15), 0);
    assert_string_equal(can_counter_result_name(CAN_COUNTER_REPEAT), "REPEAT");
    assert_string_equal(can_counter_result_name(CAN_COUNTER_SKIP), "SKIP");
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(first_frame_is_accepted_then_plus_one_mod_16),
        cmocka_unit_test(repeat_is_discarded_skip_is_used_both_are_errors),
        cmocka_unit_test(value_above_15_is_invalid_and_keeps_the_reference),
        cmocka_unit_test(late_frame_is_discarded_and_keeps_the_newer_reference),
        cmocka_unit_test(five_errors_in_a_row_fault_four_do_not),
        cmocka_unit_test(fault_clears_after_five_good_frames),
        cmocka_unit_test(one_error_in_two_never_faults_two_in_three_does),
        cmocka_unit_test(resync_forgets_the_value_but_keeps_the_fault_reset_clears_all),
        cmocka_unit_test(next_and_names),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
