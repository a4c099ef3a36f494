/*
 * test_cycle_stats.c — the wake-up latency histogram (platform/linux/daemon/cycle_stats.h):
 * 5 µs bins, negative latencies counted as 0, everything beyond the last bin in it, quantiles as
 * the upper edge of the bin that reaches the fraction, and the summary line (nothing before the
 * first cycle). Expected figures worked out by hand from the bin width.
 */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cmocka.h>

#include "cycle_stats.h"

static daemon_cycle_stats_t st;

static int reset(void **state)
{
    (void)state;
    memset(&st, 0, sizeof st);
    return 0;
}

static void test_latencies_fall_into_5_us_bins(void **state)
{
    (void)state;
    cycle_stats_add(&st, -7000);  /* a tick seen before its ideal time: 0 */
    cycle_stats_add(&st, 4999);   /* bin 0 */
    cycle_stats_add(&st, 5000);   /* bin 1 */
    cycle_stats_add(&st, 12000);  /* bin 2 */
    assert_int_equal(st.n, 4);
    assert_int_equal(st.bins[0], 2);
    assert_int_equal(st.bins[1], 1);
    assert_int_equal(st.bins[2], 1);
    assert_int_equal(st.sum_ns, 4999 + 5000 + 12000);
    assert_int_equal(st.max_ns, 12000);
    /* half the cycles below 5 us, three quarters below 10 us, all below 15 us */
    assert_int_equal(cycle_stats_quantile_ns(&st, 0.5), 5000);
    assert_int_equal(cycle_stats_quantile_ns(&st, 0.75), 10000);
    assert_int_equal(cycle_stats_quantile_ns(&st, 1.0), 15000);
}

static void test_a_latency_beyond_10_ms_goes_into_the_last_bin(void **state)
{
    (void)state;
    cycle_stats_add(&st, 2500000000ll); /* 2.5 s */
    assert_int_equal(st.bins[CYCLE_STATS_BINS - 1], 1);
    assert_int_equal(st.max_ns, 2500000000ll);
    assert_int_equal(cycle_stats_quantile_ns(&st, 0.99), 10000000);
    /* a fraction no bin reaches (above 1): the histogram's end */
    assert_int_equal(cycle_stats_quantile_ns(&st, 2.0), 10000000);
}

static void test_the_summary_line(void **state)
{
    (void)state;
    char *text = NULL;
    size_t len = 0;
    FILE *f = open_memstream(&text, &len);
    assert_non_null(f);
    cycle_stats_print(&st, "wake latency", f); /* no cycle yet: no line */
    assert_int_equal(fflush(f), 0);
    assert_int_equal(len, 0);
    cycle_stats_add(&st, 1000);
    cycle_stats_add(&st, 3000);
    cycle_stats_add(&st, 23000);
    cycle_stats_print(&st, "wake latency", f);
    assert_int_equal(fclose(f), 0);
    assert_string_equal(text, "latctld: wake latency over 3 cycles: mean 9.0 us, p99 < 25 us, "
                              "max 23.0 us\n");
    free(text);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test_setup(test_latencies_fall_into_5_us_bins, reset),
        cmocka_unit_test_setup(test_a_latency_beyond_10_ms_goes_into_the_last_bin, reset),
        cmocka_unit_test_setup(test_the_summary_line, reset),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
