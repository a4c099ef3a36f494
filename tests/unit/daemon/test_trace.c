/*
 * test_trace.c — the per-cycle CSV trace (platform/linux/daemon/trace.h): off is a no-op, rows
 * are the header's columns in order (read back with sscanf), flushing waits for its row count,
 * and a file that cannot be opened or written is reported: once on stderr while running, and
 * by trace_close's false at the end (/dev/full refuses every write with ENOSPC).
 */
#include <errno.h>
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include <cmocka.h>

#include "trace.h"

static const char HEADER[] = "time_s,state,faults,delta,delta_ff,e_d,e_d_dot,e_phi,e_phi_dot,"
                             "k_r,k1,k2,k3,k4,index,flags,vx,reason,blend,clamp,steer_angle,"
                             "act_residual\n";

static char path[64];

static int setup(void **state)
{
    (void)state;
    snprintf(path, sizeof path, "/tmp/latctl_trace_test_%ld.csv", (long)getpid());
    return 0;
}

static int teardown(void **state)
{
    (void)state;
    (void)unlink(path);
    return 0;
}

static char *read_all(const char *p)
{
    FILE *f = fopen(p, "r");
    assert_non_null(f);
    static char text[8192];
    const size_t n = fread(text, 1, sizeof text - 1, f);
    text[n] = '\0';
    fclose(f);
    return text;
}

static const daemon_trace_engage_t ENG = {7u, 0.25f, true, -0.0125f, 0.5f};

static void test_off_is_a_no_op(void **state)
{
    (void)state;
    daemon_trace_t tr;
    memset(&tr, 0xa5, sizeof tr);
    assert_true(trace_open(&tr, NULL));
    assert_null(tr.f);
    trace_row(&tr, 1.0, 2u, 3u, NULL, 4.0f, &ENG);
    assert_int_equal(tr.rows_since_flush, 0);
    trace_flush(&tr, 0);
    assert_true(trace_close(&tr));
}

static void test_rows_follow_the_header(void **state)
{
    (void)state;
    daemon_trace_t tr;
    assert_true(trace_open(&tr, path));
    lat_result_t r;
    memset(&r, 0, sizeof r);
    r.delta_rad = 0.125f;
    r.delta_ff_rad = -0.0625f;
    r.e[LAT_E_D] = 0.5f;
    r.e[LAT_E_D_DOT] = -1.5f;
    r.e[LAT_E_PHI] = 0.03125f;
    r.e[LAT_E_PHI_DOT] = 2.0f;
    r.k_r_1_m = 0.01f;
    r.k[0] = 1.0f;
    r.k[1] = 2.0f;
    r.k[2] = 3.0f;
    r.k[3] = 4.0f;
    r.match_index = 42u;
    r.flags = 5u;
    trace_row(&tr, 0.01, 2u, 0u, &r, 12.5f, &ENG);
    const daemon_trace_engage_t idle = {1u, 0.0f, false, 0.0f, 0.0f};
    trace_row(&tr, 0.02, 3u, 0x8010u, NULL, NAN, &idle);
    assert_int_equal(tr.rows_since_flush, 2);
    assert_true(trace_close(&tr));
    assert_null(tr.f);

    const char *text = read_all(path);
    assert_memory_equal(text, HEADER, sizeof HEADER - 1);
    const char *row = text + sizeof HEADER - 1;
    double t, v[11], vx, blend, angle, resid;
    unsigned st, faults, index, flags, reason, clamp;
    int used = 0;
    assert_int_equal(sscanf(row, "%lf,%u,%u,%lf,%lf,%lf,%lf,%lf,%lf,%lf,%lf,%lf,%lf,%lf,%u,%u,"
                                 "%lf,%u,%lf,%u,%lf,%lf\n%n",
                            &t, &st, &faults, &v[0], &v[1], &v[2], &v[3], &v[4], &v[5], &v[6],
                            &v[7], &v[8], &v[9], &v[10], &index, &flags, &vx, &reason, &blend,
                            &clamp, &angle, &resid, &used),
                     22);
    assert_float_equal(t, 0.01, 1e-12);
    assert_int_equal(st, 2);
    assert_int_equal(faults, 0);
    const double want[11] = {0.125, -0.0625, 0.5, -1.5, 0.03125, 2.0, 0.01, 1.0, 2.0, 3.0, 4.0};
    for (int i = 0; i < 11; i++) {
        assert_float_equal(v[i], want[i], 1e-8);
    }
    assert_int_equal(index, 42);
    assert_int_equal(flags, 5);
    assert_float_equal(vx, 12.5, 0.0);
    assert_int_equal(reason, 7);
    assert_float_equal(blend, 0.25, 0.0);
    assert_int_equal(clamp, 1);
    assert_float_equal(angle, -0.0125, 1e-9);
    assert_float_equal(resid, 0.5, 0.0);
    /* the core did not run: its 11 columns nan, index and flags 0; vx nan too */
    assert_string_equal(row + used, "0.020000000,3,32784,nan,nan,nan,nan,nan,nan,nan,nan,nan,nan,"
                                    "nan,0,0,nan,1,0,0,0,0\n");
}

static void test_flush_waits_for_its_row_count(void **state)
{
    (void)state;
    daemon_trace_t tr;
    assert_true(trace_open(&tr, path));
    const daemon_trace_engage_t idle = {0u, 0.0f, false, 0.0f, 0.0f};
    trace_row(&tr, 0.0, 0u, 0u, NULL, 0.0f, &idle);
    trace_flush(&tr, 2);
    assert_int_equal(tr.rows_since_flush, 1);
    assert_string_equal(read_all(path), ""); /* still in the 256 KiB buffer */
    trace_row(&tr, 0.0, 0u, 0u, NULL, 0.0f, &idle);
    trace_flush(&tr, 2);
    assert_int_equal(tr.rows_since_flush, 0);
    const char *text = read_all(path);
    assert_memory_equal(text, HEADER, sizeof HEADER - 1);
    assert_int_equal(strlen(text), sizeof HEADER - 1 + 2 * strlen("0.000000000,0,0,nan,nan,nan,"
                                                                  "nan,nan,nan,nan,nan,nan,nan,"
                                                                  "nan,0,0,0,0,0,0,0,0\n"));
    assert_true(trace_close(&tr));
}

static void test_a_path_that_cannot_be_opened(void **state)
{
    (void)state;
    daemon_trace_t tr;
    errno = 0;
    assert_false(trace_open(&tr, "/nonexistent-dir/trace.csv"));
    assert_int_equal(errno, ENOENT);
    assert_null(tr.f);
    assert_null(tr.buf);
    assert_true(trace_close(&tr)); /* nothing open: nothing failed */
}

/** Run `fn` with stderr going into a temporary file; returns what it wrote. */
static char *capture_stderr(void (*fn)(daemon_trace_t *), daemon_trace_t *tr)
{
    static char text[1024];
    FILE *tmp = tmpfile();
    assert_non_null(tmp);
    fflush(stderr);
    const int saved = dup(STDERR_FILENO);
    assert_true(saved >= 0);
    assert_true(dup2(fileno(tmp), STDERR_FILENO) >= 0);
    fn(tr);
    fflush(stderr);
    assert_true(dup2(saved, STDERR_FILENO) >= 0);
    close(saved);
    rewind(tmp);
    const size_t n = fread(text, 1, sizeof text - 1, tmp);
    text[n] = '\0';
    fclose(tmp);
    return text;
}

static void two_failing_flushes(daemon_trace_t *tr)
{
    const daemon_trace_engage_t idle = {0u, 0.0f, false, 0.0f, 0.0f};
    trace_row(tr, 0.0, 0u, 0u, NULL, 0.0f, &idle);
    trace_flush(tr, 1);
    trace_row(tr, 0.0, 0u, 0u, NULL, 0.0f, &idle);
    trace_flush(tr, 1);
}

static void test_a_full_disk_is_told_once_and_at_close(void **state)
{
    (void)state;
    daemon_trace_t tr;
    assert_true(trace_open(&tr, "/dev/full"));
    const char *err = capture_stderr(two_failing_flushes, &tr);
    assert_true(tr.failed);
    assert_string_equal(err, "latctld: warning: trace write failed: No space left on device\n");
    assert_false(trace_close(&tr));
    assert_null(tr.f);
}

static void test_close_reports_a_write_that_fails_only_there(void **state)
{
    (void)state;
    daemon_trace_t tr;
    assert_true(trace_open(&tr, "/dev/full")); /* the header waits in the buffer */
    assert_false(tr.failed);
    assert_false(trace_close(&tr)); /* fclose's own flush fails */
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_off_is_a_no_op),
        cmocka_unit_test_setup_teardown(test_rows_follow_the_header, setup, teardown),
        cmocka_unit_test_setup_teardown(test_flush_waits_for_its_row_count, setup, teardown),
        cmocka_unit_test(test_a_path_that_cannot_be_opened),
        cmocka_unit_test(test_a_full_disk_is_told_once_and_at_close),
        cmocka_unit_test(test_close_reports_a_write_that_fails_only_there),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
