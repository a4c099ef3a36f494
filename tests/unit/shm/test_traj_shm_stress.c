/*
 * test_traj_shm_stress.c — the seqlock under fire. A writer thread republishes the object as
 * fast as it can; every publication g is self-consistent by construction (count, origin, time
 * and every point's y and θ all derive from g), so a snapshot mixing two publications cannot
 * pass the consistency check below. The reader (its own mapping, as another process would
 * have) takes STRESS_READS snapshots and requires: zero accepted snapshots that are torn;
 * accepted generations never go backwards; new generations keep being accepted (none lost
 * forever: in every window of STRESS_WINDOW reads during which the writer published at least
 * STRESS_BUSY_WRITER generations, a newer one is accepted — windows where the scheduler ran
 * only the reader prove nothing either way); and after the writer stops the very last
 * publication is read.
 */
#include <pthread.h>
#include <sched.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stdatomic.h>
#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>
#include <unistd.h>

#include <cmocka.h>

#include "traj_shm_reader.h"
#include "traj_shm_writer.h"

#define STRESS_CAP 64u
#define STRESS_READS 1000000u
#define STRESS_WINDOW 100000u
#define STRESS_BUSY_WRITER 1000u

typedef struct {
    traj_shm_writer_t *w;
    atomic_bool stop;
    atomic_uint_least64_t published; /* generations written so far */
} writer_arg_t;

/* Publication g: count 2..STRESS_CAP, points along +x, y and θ carry g (exact in float32). */
static uint32_t count_of(uint64_t g)
{
    return 2u + (uint32_t)(g % (STRESS_CAP - 1u));
}

static float mark_of(uint64_t g)
{
    return (float)(g & 0xFFFFFu);
}

static void fill(uint64_t g, lat_traj_point_t *pts)
{
    for (uint32_t i = 0; i < count_of(g); ++i) {
        pts[i] = (lat_traj_point_t){.x_m = (float)i, .y_m = mark_of(g), .theta_rad = mark_of(g),
                                    .kappa_1_m = 0.0f};
    }
}

static void *writer_main(void *p)
{
    writer_arg_t *const a = p;
    lat_traj_point_t pts[STRESS_CAP];
    uint64_t g = 0;
    while (!atomic_load_explicit(&a->stop, memory_order_relaxed)) {
        ++g;
        fill(g, pts);
        if (traj_shm_writer_publish(a->w, pts, count_of(g), (int32_t)(g & 0x7FFFFFFF),
                                    -(int32_t)(g & 0x7FFFFFFF), (int64_t)g) != TRAJ_SHM_OK) {
            break;
        }
        atomic_store_explicit(&a->published, g, memory_order_relaxed);
    }
    return NULL;
}

/* True when the snapshot is exactly one publication. */
static bool self_consistent(const traj_shm_snapshot_t *s, const lat_traj_point_t *pts)
{
    const uint64_t g = (uint64_t)s->publish_time_ns;
    if (s->count != count_of(g) || s->origin_x_mm != (int32_t)(g & 0x7FFFFFFF) ||
        s->origin_y_mm != -(int32_t)(g & 0x7FFFFFFF)) {
        return false;
    }
    for (uint32_t i = 0; i < s->count; ++i) {
        const uint32_t want_x = i;
        if ((uint32_t)pts[i].x_m != want_x || pts[i].y_m < mark_of(g) || pts[i].y_m > mark_of(g) ||
            pts[i].theta_rad < mark_of(g) || pts[i].theta_rad > mark_of(g)) {
            return false;
        }
    }
    return true;
}

static void million_reads_never_torn_never_starved(void **state)
{
    (void)state;
    char name[64];
    (void)snprintf(name, sizeof name, "/latctl_test_stress_%ld", (long)getpid());
    (void)traj_shm_unlink(name);
    traj_shm_writer_t w;
    traj_shm_reader_t r;
    assert_int_equal(traj_shm_writer_open(&w, name, STRESS_CAP), TRAJ_SHM_OK);
    assert_int_equal(traj_shm_reader_open(&r, name), TRAJ_SHM_OK);

    writer_arg_t arg = {.w = &w};
    atomic_init(&arg.stop, false);
    atomic_init(&arg.published, 0);
    pthread_t thread;
    assert_int_equal(pthread_create(&thread, NULL, writer_main, &arg), 0);
    /* Count reads from the first publication on: before it there is nothing to tear. */
    while (traj_shm_reader_seq(&r) == 0u) {
        (void)sched_yield();
    }

    lat_traj_point_t snap[STRESS_CAP];
    uint64_t accepted = 0, busy = 0, empty = 0, torn_accepted = 0, other = 0, new_generations = 0;
    uint64_t last_g = 0, last_g_window_start = 0, published_window_start = 0;
    unsigned starved_windows = 0, busy_windows = 0;
    bool backwards = false;
    for (uint32_t i = 0; i < STRESS_READS; ++i) {
        traj_shm_snapshot_t s;
        const traj_shm_status_t st = traj_shm_reader_snapshot(&r, snap, STRESS_CAP, &s);
        if (st == TRAJ_SHM_OK) {
            ++accepted;
            torn_accepted += self_consistent(&s, snap) ? 0u : 1u;
            const uint64_t g = (uint64_t)s.publish_time_ns;
            backwards = backwards || g < last_g;
            new_generations += g > last_g ? 1u : 0u;
            last_g = g > last_g ? g : last_g;
        } else if (st == TRAJ_SHM_BUSY) {
            ++busy;
        } else if (st == TRAJ_SHM_EMPTY) {
            ++empty;
        } else {
            ++other;
        }
        if ((i + 1u) % STRESS_WINDOW == 0u) {
            const uint64_t published = atomic_load_explicit(&arg.published, memory_order_relaxed);
            if (published - published_window_start >= STRESS_BUSY_WRITER) {
                ++busy_windows;
                starved_windows += last_g <= last_g_window_start ? 1u : 0u;
            }
            last_g_window_start = last_g;
            published_window_start = published;
        }
    }
    atomic_store(&arg.stop, true);
    assert_int_equal(pthread_join(thread, NULL), 0);

    traj_shm_snapshot_t final_snap;
    const traj_shm_status_t final_status =
        traj_shm_reader_snapshot(&r, snap, STRESS_CAP, &final_snap);
    const uint64_t torn_copies = r.torn_copies;
    /* Clean up before judging, so that a failing run leaves no object behind. */
    traj_shm_reader_close(&r);
    traj_shm_writer_close(&w);
    assert_int_equal(traj_shm_unlink(name), TRAJ_SHM_OK);
    const uint64_t published = atomic_load(&arg.published);
    printf("stress: %u reads, %llu published, %llu accepted (%llu new generations), %llu busy, "
           "%llu empty, %llu torn copies rejected, %llu torn accepted, "
           "%u/%u windows with a busy writer starved\n",
           STRESS_READS, (unsigned long long)published, (unsigned long long)accepted,
           (unsigned long long)new_generations, (unsigned long long)busy,
           (unsigned long long)empty, (unsigned long long)torn_copies,
           (unsigned long long)torn_accepted, starved_windows,
           busy_windows);
    assert_int_equal(torn_accepted, 0);
    assert_int_equal(other, 0);
    assert_false(backwards);
    assert_int_equal(starved_windows, 0);
    assert_true(new_generations >= STRESS_READS / STRESS_WINDOW);
    assert_int_equal(final_status, TRAJ_SHM_OK);
    assert_int_equal((uint64_t)final_snap.publish_time_ns, published);
    assert_true(self_consistent(&final_snap, snap));
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(million_reads_never_torn_never_starved),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
