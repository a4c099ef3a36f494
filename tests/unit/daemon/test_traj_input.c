/*
 * test_traj_input.c — the trajectory from shm: last good kept, bad content rejected, staleness,
 * a replaced object (platform/linux/daemon/traj_input.h). Uses a real POSIX shm object written by
 * the C writer (platform/linux/shm/traj_shm_writer.h), named after the test's pid.
 */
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

#include "fault_bits.h"
#include "traj_input.h"
#include "traj_shm_writer.h"

#define S 1000000000ll
#define N 50u

typedef struct {
    char name[64];
    traj_shm_writer_t w;
    daemon_traj_input_t ti;
    lat_traj_point_t pts[N];
} fixture_t;

static void make_points(fixture_t *f, float y)
{
    for (unsigned i = 0; i < N; i++) {
        f->pts[i] = (lat_traj_point_t){(float)i, y, 0.0f, 0.0f};
    }
}

static int setup(void **state)
{
    static fixture_t f;
    memset(&f, 0, sizeof f);
    snprintf(f.name, sizeof f.name, "/latctl_daemon_test_%ld", (long)getpid());
    (void)traj_shm_unlink(f.name);
    if (!traj_input_init(&f.ti, f.name, 1 * S, false, NULL)) {
        return -1;
    }
    f.w.fd = -1;
    *state = &f;
    return 0;
}

static int teardown(void **state)
{
    fixture_t *f = *state;
    traj_input_close(&f->ti);
    traj_shm_writer_close(&f->w);
    (void)traj_shm_unlink(f->name);
    return 0;
}

static void publish(fixture_t *f, float y, int32_t ox, int64_t publish_ns)
{
    if (f->w.header == NULL) {
        assert_int_equal(traj_shm_writer_open(&f->w, f->name, N), TRAJ_SHM_OK);
    }
    make_points(f, y);
    assert_int_equal(traj_shm_writer_publish(&f->w, f->pts, N, ox, 0, publish_ns), TRAJ_SHM_OK);
}

static void test_no_object_is_no_traj(void **state)
{
    fixture_t *f = *state;
    traj_input_poll(&f->ti, 0);
    assert_int_equal(traj_input_faults(&f->ti, 0), FAULT_NO_TRAJ);
    assert_null(traj_input_view(&f->ti, 0));
}

static void test_a_valid_publish_becomes_the_trajectory(void **state)
{
    fixture_t *f = *state;
    publish(f, 1.5f, 123456, 0);
    traj_input_poll(&f->ti, 5 * S);
    assert_int_equal(traj_input_faults(&f->ti, 5 * S), 0);
    const lat_traj_t *t = traj_input_view(&f->ti, 5 * S);
    assert_non_null(t);
    assert_int_equal(t->count, N);
    assert_int_equal(t->origin_x_mm, 123456);
    assert_float_equal(t->points[N - 1].x_m, (float)(N - 1), 0.0f);
    assert_float_equal(t->points[3].y_m, 1.5f, 0.0f);
}

static void test_bad_content_is_rejected_and_the_last_good_kept(void **state)
{
    fixture_t *f = *state;
    publish(f, 1.0f, 0, 0);
    traj_input_poll(&f->ti, 0);
    const uint32_t good_id = traj_input_view(&f->ti, 0)->id;
    make_points(f, 2.0f);
    f->pts[7].kappa_1_m = NAN;
    assert_int_equal(traj_shm_writer_publish(&f->w, f->pts, N, 0, 0, 0), TRAJ_SHM_OK);
    traj_input_poll(&f->ti, S / 10);
    assert_int_equal(traj_input_faults(&f->ti, S / 10), FAULT_TRAJ_INVALID);
    const lat_traj_t *t = traj_input_view(&f->ti, S / 10);
    assert_non_null(t);
    assert_int_equal(t->id, good_id);
    assert_float_equal(t->points[0].y_m, 1.0f, 0.0f);
    /* a duplicated point (zero-length segment) too */
    make_points(f, 2.0f);
    f->pts[9] = f->pts[8];
    assert_int_equal(traj_shm_writer_publish(&f->w, f->pts, N, 0, 0, 0), TRAJ_SHM_OK);
    traj_input_poll(&f->ti, S / 5);
    assert_int_equal(traj_input_faults(&f->ti, S / 5), FAULT_TRAJ_INVALID);
    /* a good one clears it */
    publish(f, 3.0f, 0, 0);
    traj_input_poll(&f->ti, S / 2);
    assert_int_equal(traj_input_faults(&f->ti, S / 2), 0);
    assert_float_equal(traj_input_view(&f->ti, S / 2)->points[0].y_m, 3.0f, 0.0f);
}

static void test_only_bad_content_is_no_traj_and_invalid(void **state)
{
    fixture_t *f = *state;
    make_points(f, 0.0f);
    assert_int_equal(traj_shm_writer_open(&f->w, f->name, N), TRAJ_SHM_OK);
    assert_int_equal(traj_shm_writer_publish(&f->w, f->pts, 1, 0, 0, 0), TRAJ_SHM_OK);
    traj_input_poll(&f->ti, 0);
    assert_int_equal(traj_input_faults(&f->ti, 0), FAULT_NO_TRAJ | FAULT_TRAJ_INVALID);
    assert_null(traj_input_view(&f->ti, 0));
}

static void test_frame_mode_age_counts_from_the_cycle_that_saw_it(void **state)
{
    fixture_t *f = *state;
    publish(f, 0.0f, 0, 999 * S); /* the writer's clock means nothing on the sample clock */
    traj_input_poll(&f->ti, 2 * S);
    assert_int_equal(traj_input_faults(&f->ti, 3 * S), 0);
    assert_int_equal(traj_input_faults(&f->ti, 3 * S + 1), FAULT_TRAJ_STALE);
    assert_null(traj_input_view(&f->ti, 3 * S + 1));
}

static void test_timer_mode_age_counts_from_the_publish_time(void **state)
{
    fixture_t *f = *state;
    traj_input_close(&f->ti);
    assert_true(traj_input_init(&f->ti, f->name, 1 * S, true, NULL));
    publish(f, 0.0f, 0, 10 * S);
    traj_input_poll(&f->ti, 10 * S + S / 2);
    assert_int_equal(traj_input_faults(&f->ti, 11 * S), 0);
    assert_int_equal(traj_input_faults(&f->ti, 11 * S + 1), FAULT_TRAJ_STALE);
    /* republishing (a planner's heartbeat) makes it fresh again */
    publish(f, 0.0f, 0, 12 * S);
    traj_input_poll(&f->ti, 12 * S);
    assert_int_equal(traj_input_faults(&f->ti, 12 * S), 0);
}

static void test_never_stale_when_disabled(void **state)
{
    fixture_t *f = *state;
    traj_input_close(&f->ti);
    assert_true(traj_input_init(&f->ti, f->name, 0, false, NULL));
    publish(f, 0.0f, 0, 0);
    traj_input_poll(&f->ti, 0);
    assert_int_equal(traj_input_faults(&f->ti, 3600 * S), 0);
}

static void test_a_replaced_object_is_found_once_stale(void **state)
{
    fixture_t *f = *state;
    publish(f, 1.0f, 0, 0);
    traj_input_poll(&f->ti, 0);
    /* the planner restarts: unlink, then a new object (its sequence restarts too) */
    traj_shm_writer_close(&f->w);
    assert_int_equal(traj_shm_unlink(f->name), TRAJ_SHM_OK);
    publish(f, 7.0f, 0, 0);
    traj_input_poll(&f->ti, S / 2); /* still fresh: the old mapping is kept, nothing new seen */
    assert_float_equal(traj_input_view(&f->ti, S / 2)->points[0].y_m, 1.0f, 0.0f);
    traj_input_poll(&f->ti, 2 * S); /* stale, and a second since the last look: reopen */
    assert_int_equal(traj_input_faults(&f->ti, 2 * S), 0);
    assert_float_equal(traj_input_view(&f->ti, 2 * S)->points[0].y_m, 7.0f, 0.0f);
}

/** A reader that logs into memory, as latctld's does into stderr. */
static char *log_text;
static size_t log_len;

static FILE *reopen_with_log(fixture_t *f)
{
    traj_input_close(&f->ti);
    FILE *log = open_memstream(&log_text, &log_len);
    assert_non_null(log);
    assert_true(traj_input_init(&f->ti, f->name, 1 * S, false, log));
    return log;
}

static void test_each_publish_is_logged_accepted_or_rejected(void **state)
{
    fixture_t *f = *state;
    FILE *log = reopen_with_log(f);
    /* an object that was never published: nothing to judge, nothing logged */
    assert_int_equal(traj_shm_writer_open(&f->w, f->name, N), TRAJ_SHM_OK);
    traj_input_poll(&f->ti, 0);
    assert_int_equal(traj_input_faults(&f->ti, 0), FAULT_NO_TRAJ);
    make_points(f, 0.0f);
    f->pts[3].x_m = f->pts[2].x_m; /* a zero-length segment at point 3, before any good one */
    f->pts[3].y_m = f->pts[2].y_m;
    assert_int_equal(traj_shm_writer_publish(&f->w, f->pts, N, 0, 0, 0), TRAJ_SHM_OK);
    traj_input_poll(&f->ti, S / 100);
    publish(f, 0.0f, -2500, 0);
    traj_input_poll(&f->ti, S / 50);
    assert_int_equal(traj_shm_writer_publish(&f->w, f->pts, 1, 0, 0, 0), TRAJ_SHM_OK);
    traj_input_poll(&f->ti, S / 25);
    assert_int_equal(fclose(log), 0);
    f->ti.log = NULL;
    char want[512];
    snprintf(want, sizeof want,
             "latctld: trajectory %s seq 2 rejected: ZERO_SEGMENT at point 3\n"
             "latctld: trajectory %s seq 4: 50 points, origin (-2500, 0) mm\n"
             "latctld: trajectory %s seq 6 rejected: %s (keeping the last good one)\n",
             f->name, f->name, f->name, traj_shm_status_name(TRAJ_SHM_BAD_COUNT));
    assert_string_equal(log_text, want);
    free(log_text);
}

static void test_a_name_gone_while_stale_keeps_the_mapping(void **state)
{
    fixture_t *f = *state;
    publish(f, 1.0f, 0, 0);
    traj_input_poll(&f->ti, 0);
    assert_int_equal(traj_shm_unlink(f->name), TRAJ_SHM_OK); /* the planner went away */
    traj_input_poll(&f->ti, 2 * S); /* stale, and the name no longer opens: keep the old one */
    assert_int_equal(traj_input_faults(&f->ti, 2 * S), FAULT_TRAJ_STALE);
    /* the planner publishes again into the object it still has mapped: fresh again */
    publish(f, 2.0f, 0, 0);
    traj_input_poll(&f->ti, 3 * S);
    assert_int_equal(traj_input_faults(&f->ti, 3 * S), 0);
    assert_float_equal(traj_input_view(&f->ti, 3 * S)->points[0].y_m, 2.0f, 0.0f);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test_setup_teardown(test_no_object_is_no_traj, setup, teardown),
        cmocka_unit_test_setup_teardown(test_a_valid_publish_becomes_the_trajectory, setup,
                                        teardown),
        cmocka_unit_test_setup_teardown(test_bad_content_is_rejected_and_the_last_good_kept,
                                        setup, teardown),
        cmocka_unit_test_setup_teardown(test_only_bad_content_is_no_traj_and_invalid, setup,
                                        teardown),
        cmocka_unit_test_setup_teardown(test_frame_mode_age_counts_from_the_cycle_that_saw_it,
                                        setup, teardown),
        cmocka_unit_test_setup_teardown(test_timer_mode_age_counts_from_the_publish_time, setup,
                                        teardown),
        cmocka_unit_test_setup_teardown(test_never_stale_when_disabled, setup, teardown),
        cmocka_unit_test_setup_teardown(test_a_replaced_object_is_found_once_stale, setup,
                                        teardown),
        cmocka_unit_test_setup_teardown(test_each_publish_is_logged_accepted_or_rejected, setup,
                                        teardown),
        cmocka_unit_test_setup_teardown(test_a_name_gone_while_stale_keeps_the_mapping, setup,
                                        teardown),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
