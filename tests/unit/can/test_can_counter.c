/* test_can_counter.c — the COUNTER policy of can_counter.h, case by case. */
#include <setjmp.h>
#include <stdbool.h>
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

static void errors_after_a_latched_fault_do_not_lengthen_it(void **state)
{
    (void)state;
    /* Ten errors in a row: the stream faults at the fifth, and the five after it must not push
     * the score past the fault level, or the five good frames of the policy would not clear it. */
    can_counter_rx_t rx = {0};
    (void)can_counter_rx_check(&rx, 0);
    for (unsigned i = 0; i < 2u * CAN_COUNTER_FAULT_SCORE; ++i) {
        assert_int_equal(can_counter_rx_check(&rx, 0), CAN_COUNTER_REPEAT);
        assert_int_equal(can_counter_rx_faulted(&rx), i + 1u >= CAN_COUNTER_FAULT_SCORE);
    }
    assert_int_equal(rx.errors_total, 2u * CAN_COUNTER_FAULT_SCORE);
    uint8_t c = 0;
    for (unsigned i = 1; i <= CAN_COUNTER_FAULT_SCORE; ++i) {
        c = can_counter_next(c);
        assert_int_equal(can_counter_rx_check(&rx, c), CAN_COUNTER_OK);
        assert_int_equal(can_counter_rx_faulted(&rx), i < CAN_COUNTER_FAULT_SCORE);
    }
    /* Clean again: one error is one step of the score, not a fault. */
    assert_int_equal(can_counter_rx_check(&rx, c), CAN_COUNTER_REPEAT);
    assert_false(can_counter_rx_faulted(&rx));
}

static void errors_total_saturates_instead_of_wrapping(void **state)
{
    (void)state;
    /* The state of a stream after 2^32 - 2 errors (4.3e9 frames: years of bus time), set
     * directly: the count must stop at its maximum, not wrap to "no errors". */
    can_counter_rx_t rx = {0};
    (void)can_counter_rx_check(&rx, 0);
    rx.errors_total = UINT32_MAX - 1u;
    assert_int_equal(can_counter_rx_check(&rx, 0), CAN_COUNTER_REPEAT);
    assert_true(rx.errors_total == UINT32_MAX);
    assert_int_equal(can_counter_rx_check(&rx, 7), CAN_COUNTER_SKIP);
    assert_true(rx.errors_total == UINT32_MAX);
    /* A good frame leaves the count alone. */
    assert_int_equal(can_counter_rx_check(&rx, 8), CAN_COUNTER_OK);
    assert_true(rx.errors_total == UINT32_MAX);
}

static void every_result_is_usable_or_not_an_unknown_one_is_not(void **state)
{
    (void)state;
    static const struct {
        can_counter_result_t result;
        bool usable;
        const char *name;
    } results[] = {
        {CAN_COUNTER_FIRST, true, "FIRST"},     {CAN_COUNTER_OK, true, "OK"},
        {CAN_COUNTER_REPEAT, false, "REPEAT"},  {CAN_COUNTER_SKIP, true, "SKIP"},
        {CAN_COUNTER_INVALID, false, "INVALID"}, {CAN_COUNTER_LATE, false, "LATE"},
        /* not a result (a corrupted variable, say): its data must not be used */
        {(can_counter_result_t)6, false, "?"},  {(can_counter_result_t)255, false, "?"},
    };
    for (size_t i = 0; i < sizeof results / sizeof results[0]; ++i) {
        assert_int_equal(can_counter_result_usable(results[i].result), results[i].usable);
        assert_string_equal(can_counter_result_name(results[i].result), results[i].name);
    }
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
        cmocka_unit_test(errors_after_a_latched_fault_do_not_lengthen_it),
        cmocka_unit_test(errors_total_saturates_instead_of_wrapping),
        cmocka_unit_test(every_result_is_usable_or_not_an_unknown_one_is_not),
        cmocka_unit_test(next_and_names),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
