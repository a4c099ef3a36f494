/*
 * test_traj_shm_check.c — the trajectory shm reader against the C writer through a real POSIX
 * shm object: every bad-content kind is rejected with its own status, good content is accepted
 * with its header fields, and a grown object is remapped.
 */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>
#include <unistd.h>

#include <cmocka.h>

#include "traj_shm_reader.h"
#include "traj_shm_writer.h"

#define CAP 32u

typedef struct {
    char name[64];
    traj_shm_writer_t w;
    traj_shm_reader_t r;
    lat_traj_point_t pts[CAP];
    lat_traj_point_t snap[CAP];
} fixture_t;

static int setup(void **state)
{
    static fixture_t f;
    memset(&f, 0, sizeof f);
    (void)snprintf(f.name, sizeof f.name, "/latctl_test_check_%ld", (long)getpid());
    (void)traj_shm_unlink(f.name);
    if (traj_shm_writer_open(&f.w, f.name, CAP) != TRAJ_SHM_OK ||
        traj_shm_reader_open(&f.r, f.name) != TRAJ_SHM_OK) {
        return -1;
    }
    /* A straight line along +x at 0.5 m spacing. */
    for (uint32_t i = 0; i < CAP; ++i) {
        f.pts[i] = (lat_traj_point_t){.x_m = 0.5f * (float)i, .y_m = 0.0f, .theta_rad = 0.0f,
                                      .kappa_1_m = 0.0f};
    }
    *state = &f;
    return 0;
}

static int teardown(void **state)
{
    fixture_t *f = *state;
    traj_shm_reader_close(&f->r);
    traj_shm_writer_close(&f->w);
    return traj_shm_unlink(f->name) == TRAJ_SHM_OK ? 0 : -1;
}

static traj_shm_status_t publish_and_read(fixture_t *f, uint32_t count, traj_shm_snapshot_t *out)
{
    assert_int_equal(traj_shm_writer_publish(&f->w, f->pts, count, 1000, -2000, 42), TRAJ_SHM_OK);
    return traj_shm_reader_snapshot(&f->r, f->snap, CAP, out);
}

static void empty_until_first_publish(void **state)
{
    fixture_t *f = *state;
    traj_shm_snapshot_t out;
    assert_int_equal(traj_shm_reader_seq(&f->r), 0);
    assert_int_equal(traj_shm_reader_snapshot(&f->r, f->snap, CAP, &out), TRAJ_SHM_EMPTY);
}

static void good_trajectory_is_copied_whole(void **state)
{
    fixture_t *f = *state;
    traj_shm_snapshot_t out;
    assert_int_equal(publish_and_read(f, 10, &out), TRAJ_SHM_OK);
    assert_int_equal(out.count, 10);
    assert_int_equal(out.capacity, CAP);
    assert_int_equal(out.seq, 2);
    assert_int_equal(out.publish_time_ns, 42);
    assert_int_equal(out.origin_x_mm, 1000);
    assert_int_equal(out.origin_y_mm, -2000);
    assert_memory_equal(f->snap, f->pts, 10 * sizeof f->pts[0]);
    assert_int_equal(traj_shm_reader_seq(&f->r), 2);
    assert_int_equal(publish_and_read(f, CAP, &out), TRAJ_SHM_OK);
    assert_int_equal(out.seq, 4);
}

static void count_below_two_or_above_capacity(void **state)
{
    fixture_t *f = *state;
    traj_shm_snapshot_t out;
    assert_int_equal(publish_and_read(f, 1, &out), TRAJ_SHM_BAD_COUNT);
    assert_int_equal(publish_and_read(f, 0, &out), TRAJ_SHM_BAD_COUNT);
    assert_int_equal(traj_shm_writer_publish(&f->w, f->pts, CAP + 1, 0, 0, 0), TRAJ_SHM_BAD_COUNT);
    /* A header claiming more than its capacity (a foreign writer). */
    f->w.header->count = CAP + 1;
    assert_int_equal(traj_shm_reader_snapshot(&f->r, f->snap, CAP, &out), TRAJ_SHM_BAD_COUNT);
    /* More points than the caller's buffer. */
    assert_int_equal(traj_shm_writer_publish(&f->w, f->pts, 20, 0, 0, 0), TRAJ_SHM_OK);
    assert_int_equal(traj_shm_reader_snapshot(&f->r, f->snap, 19, &out), TRAJ_SHM_BUFFER_TOO_SMALL);
}

static void each_non_finite_field(void **state)
{
    fixture_t *f = *state;
    const float bad[] = {NAN, INFINITY, -INFINITY};
    for (size_t b = 0; b < 3; ++b) {
        for (unsigned field = 0; field < 4; ++field) {
            lat_traj_point_t saved = f->pts[5];
            float *fields[4] = {&f->pts[5].x_m, &f->pts[5].y_m, &f->pts[5].theta_rad,
                                &f->pts[5].kappa_1_m};
            *fields[field] = bad[b];
            traj_shm_snapshot_t out;
            assert_int_equal(publish_and_read(f, 10, &out), TRAJ_SHM_NONFINITE);
            assert_int_equal(out.bad_index, 5);
            f->pts[5] = saved;
        }
    }
}

static void zero_length_segment(void **state)
{
    fixture_t *f = *state;
    f->pts[7] = f->pts[6];
    traj_shm_snapshot_t out;
    assert_int_equal(publish_and_read(f, 10, &out), TRAJ_SHM_ZERO_SEGMENT);
    assert_int_equal(out.bad_index, 7);
    /* 1 cm apart is a real (dense) path. */
    f->pts[7].x_m = f->pts[6].x_m + 0.01f;
    assert_int_equal(publish_and_read(f, 10, &out), TRAJ_SHM_OK);
}

static void absurd_curvature(void **state)
{
    fixture_t *f = *state;
    traj_shm_snapshot_t out;
    f->pts[3].kappa_1_m = -1.5f;
    assert_int_equal(publish_and_read(f, 10, &out), TRAJ_SHM_BAD_KAPPA);
    assert_int_equal(out.bad_index, 3);
    f->pts[3].kappa_1_m = TRAJ_SHM_MAX_KAPPA_1_M; /* the limit itself is allowed */
    assert_int_equal(publish_and_read(f, 10, &out), TRAJ_SHM_OK);
}

static void bad_header_fields(void **state)
{
    fixture_t *f = *state;
    traj_shm_snapshot_t out;
    assert_int_equal(publish_and_read(f, 10, &out), TRAJ_SHM_OK);
    traj_shm_header_t *const h = f->w.header;
    h->magic[0] = 'X';
    assert_int_equal(traj_shm_reader_snapshot(&f->r, f->snap, CAP, &out), TRAJ_SHM_BAD_MAGIC);
    h->magic[0] = 'L';
    h->version = 2;
    assert_int_equal(traj_shm_reader_snapshot(&f->r, f->snap, CAP, &out), TRAJ_SHM_BAD_VERSION);
    h->version = TRAJ_SHM_VERSION;
    h->header_bytes = 48;
    assert_int_equal(traj_shm_reader_snapshot(&f->r, f->snap, CAP, &out),
                     TRAJ_SHM_BAD_HEADER_BYTES);
    h->header_bytes = TRAJ_SHM_HEADER_BYTES;
    h->capacity = 0;
    assert_int_equal(traj_shm_reader_snapshot(&f->r, f->snap, CAP, &out), TRAJ_SHM_BAD_CAPACITY);
    h->capacity = CAP + 1; /* claims more than the object holds */
    assert_int_equal(traj_shm_reader_snapshot(&f->r, f->snap, CAP, &out), TRAJ_SHM_TOO_SMALL);
    h->capacity = CAP;
    assert_int_equal(traj_shm_reader_snapshot(&f->r, f->snap, CAP, &out), TRAJ_SHM_OK);
}

static void writer_stuck_mid_write_is_busy_never_half_data(void **state)
{
    fixture_t *f = *state;
    traj_shm_snapshot_t out;
    assert_int_equal(publish_and_read(f, 10, &out), TRAJ_SHM_OK);
    f->w.header->seq += 1u; /* a writer that died between its two increments */
    f->w.header->count = 3;
    assert_int_equal(traj_shm_reader_snapshot(&f->r, f->snap, CAP, &out), TRAJ_SHM_BUSY);
    f->w.header->seq += 1u;
    assert_int_equal(traj_shm_reader_snapshot(&f->r, f->snap, CAP, &out), TRAJ_SHM_OK);
    assert_int_equal(out.count, 3);
}

static void next_writer_steps_over_a_dead_writers_odd_seq(void **state)
{
    fixture_t *f = *state;
    traj_shm_snapshot_t out;
    assert_int_equal(publish_and_read(f, 10, &out), TRAJ_SHM_OK);
    f->w.header->seq += 1u; /* died mid-update: seq 3 */
    traj_shm_writer_close(&f->w);
    assert_int_equal(traj_shm_writer_open(&f->w, f->name, CAP), TRAJ_SHM_OK);
    assert_int_equal(publish_and_read(f, 12, &out), TRAJ_SHM_OK);
    assert_int_equal(out.seq, 6); /* 3 stepped over to 5, published as 6 */
    assert_int_equal(out.count, 12);
}

static void writer_reopen_grows_and_reader_remaps(void **state)
{
    fixture_t *f = *state;
    traj_shm_snapshot_t out;
    assert_int_equal(publish_and_read(f, 10, &out), TRAJ_SHM_OK);
    const uint64_t seq = out.seq;
    traj_shm_writer_close(&f->w);
    assert_int_equal(traj_shm_writer_open(&f->w, f->name, 4 * CAP), TRAJ_SHM_OK);
    assert_int_equal(traj_shm_writer_capacity(&f->w), 4 * CAP);
    static lat_traj_point_t big[4 * CAP], big_snap[4 * CAP];
    for (uint32_t i = 0; i < 4 * CAP; ++i) {
        big[i] = (lat_traj_point_t){.x_m = (float)i, .y_m = 1.0f};
    }
    assert_int_equal(traj_shm_writer_publish(&f->w, big, 4 * CAP, 0, 0, 7), TRAJ_SHM_OK);
    assert_int_equal(traj_shm_reader_snapshot(&f->r, big_snap, 4 * CAP, &out), TRAJ_SHM_OK);
    assert_int_equal(out.count, 4 * CAP);
    assert_true(out.seq > seq); /* the sequence continued across the reopen */
    assert_memory_equal(big_snap, big, sizeof big);
    /* Reopening smaller never shrinks. */
    traj_shm_writer_close(&f->w);
    assert_int_equal(traj_shm_writer_open(&f->w, f->name, 2), TRAJ_SHM_OK);
    assert_int_equal(traj_shm_writer_capacity(&f->w), 4 * CAP);
}

static void missing_object_and_bad_capacity(void **state)
{
    (void)state;
    traj_shm_reader_t r;
    assert_int_equal(traj_shm_reader_open(&r, "/latctl_test_no_such_object"), TRAJ_SHM_NO_OBJECT);
    traj_shm_reader_close(&r);
    traj_shm_writer_t w;
    assert_int_equal(traj_shm_writer_open(&w, "/latctl_test_never", 0), TRAJ_SHM_BAD_CAPACITY);
    assert_int_equal(traj_shm_unlink("/latctl_test_never"), TRAJ_SHM_NO_OBJECT);
    assert_string_equal(traj_shm_status_name(TRAJ_SHM_ZERO_SEGMENT), "ZERO_SEGMENT");
}

/* Every status prints as its enum name without the prefix (what logs and the Python mirror
 * show); a value outside the enum prints as "?". */
static void every_status_has_its_name(void **state)
{
    (void)state;
    static const char *const names[] = {
        "OK",           "EMPTY",      "BUSY",       "NO_OBJECT",        "SYS_ERROR",
        "TOO_SMALL",    "BAD_MAGIC",  "BAD_VERSION", "BAD_HEADER_BYTES", "BAD_CAPACITY",
        "BAD_COUNT",    "BUFFER_TOO_SMALL", "NONFINITE", "ZERO_SEGMENT", "BAD_KAPPA",
    };
    for (unsigned i = 0; i < sizeof names / sizeof names[0]; i++) {
        assert_string_equal(traj_shm_status_name((traj_shm_status_t)i), names[i]);
    }
    assert_string_equal(traj_shm_status_name((traj_shm_status_t)99), "?");
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test_setup_teardown(empty_until_first_publish, setup, teardown),
        cmocka_unit_test_setup_teardown(good_trajectory_is_copied_whole, setup, teardown),
        cmocka_unit_test_setup_teardown(count_below_two_or_above_capacity, setup, teardown),
        cmocka_unit_test_setup_teardown(each_non_finite_field, setup, teardown),
        cmocka_unit_test_setup_teardown(zero_length_segment, setup, teardown),
        cmocka_unit_test_setup_teardown(absurd_curvature, setup, teardown),
        cmocka_unit_test_setup_teardown(bad_header_fields, setup, teardown),
        cmocka_unit_test_setup_teardown(writer_stuck_mid_write_is_busy_never_half_data, setup,
                                        teardown),
        cmocka_unit_test_setup_teardown(next_writer_steps_over_a_dead_writers_odd_seq, setup,
                                        teardown),
        cmocka_unit_test_setup_teardown(writer_reopen_grows_and_reader_remaps, setup, teardown),
        cmocka_unit_test(missing_object_and_bad_capacity),
        cmocka_unit_test(every_status_has_its_name),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
