/*
 * test_telemetry.c — cmocka tests of the LCM publisher (platform/linux/telemetry/telemetry.h).
 * The oracle is LCM's own log reader (lcm_eventlog) and its generated decoders: what the worker
 * published is read back from a file:// log, record by record.
 *   - every record the ring accepted is published once, in order; with the worker stuck (its log
 *     is a FIFO nobody reads) the ring fills, and each refused push is counted, never published;
 *   - a provider that refuses every publish (LCM's file provider opened for reading) has each
 *     refusal counted;
 *   - a trajectory reason is cut to TELEMETRY_REASON_MAX - 1 bytes, NULL is "";
 *   - open fails with a clear message for a bad provider, no memory, or no thread.
 */
#include <errno.h>
#include <fcntl.h>
#include <pthread.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

#include <cmocka.h>
#include <lcm/eventlog.h>

#include "libc_fault.h"
#include "telemetry.h"

static char scratch[64];
static char err[256];

static const char *scratch_path(const char *name)
{
    static char path[128];
    (void)snprintf(path, sizeof path, "%s/%s", scratch, name);
    return path;
}

static const char *file_url(const char *path, const char *mode)
{
    static char url[192];
    (void)snprintf(url, sizeof url, "file://%s?mode=%s", path, mode);
    return url;
}

static latctl_lcm_cycle_t cycle_record(int64_t i)
{
    latctl_lcm_cycle_t c;
    memset(&c, 0, sizeof c);
    c.cycle = i;
    c.utime = 1000 * i;
    c.delta_rad = (float)i * 1e-3f;
    return c;
}

/* The cycle numbers logged on LATCTL_CYCLE into cycles[0..cap), and the traj events decoded into
 * events[0..events_cap) (their reasons owned by the caller: free with _decode_cleanup). */
static size_t read_log(const char *path, int64_t *cycles, size_t cap,
                       latctl_lcm_traj_event_t *events, size_t events_cap, size_t *n_events)
{
    lcm_eventlog_t *const log = lcm_eventlog_create(path, "r");
    assert_non_null(log);
    size_t n = 0;
    *n_events = 0;
    for (lcm_eventlog_event_t *ev = lcm_eventlog_read_next_event(log); ev != NULL;
         ev = lcm_eventlog_read_next_event(log)) {
        if (strcmp(ev->channel, TELEMETRY_CHANNEL_CYCLE) == 0) {
            latctl_lcm_cycle_t c;
            assert_true(latctl_lcm_cycle_t_decode(ev->data, 0, ev->datalen, &c) > 0);
            assert_true(n < cap);
            cycles[n++] = c.cycle;
            assert_true(c.utime == 1000 * c.cycle);
        } else {
            assert_string_equal(ev->channel, TELEMETRY_CHANNEL_TRAJ);
            assert_true(*n_events < events_cap);
            assert_true(latctl_lcm_traj_event_t_decode(ev->data, 0, ev->datalen,
                                                       &events[*n_events]) > 0);
            (*n_events)++;
        }
        lcm_eventlog_free_event(ev);
    }
    lcm_eventlog_destroy(log);
    return n;
}

typedef struct {
    int fifo_fd;
    const char *copy_path;
} drain_t;

/* Copy the FIFO to a regular file until the writer closes it (LCM's reader wants a file). */
static void *drain_fifo(void *arg)
{
    const drain_t *const d = arg;
    FILE *const out = fopen(d->copy_path, "wb");
    if (out == NULL) {
        return "cannot create the log copy";
    }
    char buf[4096];
    ssize_t n;
    while ((n = read(d->fifo_fd, buf, sizeof buf)) > 0) {
        if (fwrite(buf, 1, (size_t)n, out) != (size_t)n) {
            (void)fclose(out);
            return "cannot write the log copy";
        }
    }
    return fclose(out) == 0 && n == 0 ? NULL : "cannot read the FIFO";
}

static void test_a_stuck_worker_fills_the_ring_and_drops_are_counted(void **state)
{
    (void)state;
    char fifo[128];
    (void)snprintf(fifo, sizeof fifo, "%s", scratch_path("stuck.fifo"));
    assert_int_equal(mkfifo(fifo, 0600), 0);
    /* a reader that never reads (yet): LCM's open for writing succeeds, its writes then block
     * once the pipe is full, and the worker stops draining the ring */
    const int fd = open(fifo, O_RDONLY | O_NONBLOCK);
    assert_true(fd >= 0);
    telemetry_t *const tel = telemetry_open(file_url(fifo, "w"), err, sizeof err);
    assert_non_null(tel);

    int64_t accepted = 0;
    for (;;) {
        const latctl_lcm_cycle_t c = cycle_record(accepted);
        if (!telemetry_push_cycle(tel, &c)) {
            break;
        }
        accepted++;
        assert_true(accepted < 1000000); /* a 64 KiB pipe holds a few hundred records */
    }
    assert_int_equal(telemetry_dropped(tel), 1);
    const latctl_lcm_cycle_t refused = cycle_record(accepted);
    assert_false(telemetry_push_cycle(tel, &refused));
    assert_false(telemetry_push_traj_event(tel, 1, 2, 3, LATCTL_LCM_TRAJ_EVENT_T_STALE, "stale"));
    assert_int_equal(telemetry_dropped(tel), 3);

    /* now read: the worker unblocks, close drains the ring, stops it and closes the log */
    assert_int_equal(fcntl(fd, F_SETFL, 0), 0);
    drain_t d = {.fifo_fd = fd, .copy_path = scratch_path("stuck.lcmlog")};
    pthread_t reader;
    assert_int_equal(pthread_create(&reader, NULL, drain_fifo, &d), 0);
    telemetry_close(tel);
    void *why = NULL;
    assert_int_equal(pthread_join(reader, &why), 0);
    assert_null(why);
    assert_int_equal(close(fd), 0);

    const size_t cap = (size_t)accepted + 16u;
    int64_t *const cycles = calloc(cap, sizeof *cycles);
    assert_non_null(cycles);
    size_t n_events;
    latctl_lcm_traj_event_t events[1];
    const size_t n = read_log(d.copy_path, cycles, cap, events, 1, &n_events);
    assert_int_equal(n, (size_t)accepted); /* every accepted record, none of the refused */
    assert_int_equal(n_events, 0);
    for (size_t i = 0; i < n; i++) {
        assert_int_equal(cycles[i], (int64_t)i);
    }
    free(cycles);
    assert_int_equal(unlink(d.copy_path), 0);
    assert_int_equal(unlink(fifo), 0);
}

/* Wait (at most 5 s) for the worker to have taken `n` publish refusals. */
static void wait_publish_errors(const telemetry_t *tel, uint64_t n)
{
    const struct timespec tick = {.tv_sec = 0, .tv_nsec = 1000000};
    for (int i = 0; i < 5000 && telemetry_publish_errors(tel) < n; i++) {
        (void)nanosleep(&tick, NULL);
    }
}

static void test_refused_publishes_are_counted(void **state)
{
    (void)state;
    char log[128];
    (void)snprintf(log, sizeof log, "%s", scratch_path("one.lcmlog"));
    telemetry_t *tel = telemetry_open(file_url(log, "w"), err, sizeof err);
    assert_non_null(tel);
    const latctl_lcm_cycle_t c = cycle_record(5);
    assert_true(telemetry_push_cycle(tel, &c));
    telemetry_close(tel);

    /* LCM's file provider opened for reading refuses every publish (it says so on stderr,
     * muted here) */
    tel = telemetry_open(file_url(log, "r"), err, sizeof err);
    assert_non_null(tel);
    const int saved_stderr = dup(STDERR_FILENO);
    const int null_fd = open("/dev/null", O_WRONLY);
    assert_true(saved_stderr >= 0 && null_fd >= 0);
    assert_int_equal(dup2(null_fd, STDERR_FILENO), STDERR_FILENO);
    const bool pushed = telemetry_push_cycle(tel, &c) && telemetry_push_cycle(tel, &c) &&
                        telemetry_push_traj_event(tel, 1, 2, 3, 0, "");
    if (pushed) {
        wait_publish_errors(tel, 3);
    }
    assert_int_equal(dup2(saved_stderr, STDERR_FILENO), STDERR_FILENO);
    assert_int_equal(close(saved_stderr), 0);
    assert_int_equal(close(null_fd), 0);
    assert_true(pushed);
    assert_int_equal(telemetry_publish_errors(tel), 3);
    assert_int_equal(telemetry_dropped(tel), 0);
    telemetry_close(tel);

    /* the log still holds the one record written */
    int64_t cycles[4];
    size_t n_events;
    latctl_lcm_traj_event_t events[1];
    assert_int_equal(read_log(log, cycles, 4, events, 1, &n_events), 1);
    assert_int_equal(cycles[0], 5);
    assert_int_equal(unlink(log), 0);
}

static void test_trajectory_events_and_their_reasons(void **state)
{
    (void)state;
    char log[128];
    (void)snprintf(log, sizeof log, "%s", scratch_path("traj.lcmlog"));
    telemetry_t *const tel = telemetry_open(file_url(log, "w"), err, sizeof err);
    assert_non_null(tel);
    char long_reason[200];
    memset(long_reason, 'r', sizeof long_reason - 1u);
    long_reason[sizeof long_reason - 1u] = '\0';
    assert_true(telemetry_push_traj_event(tel, 7, 42, 100, LATCTL_LCM_TRAJ_EVENT_T_REJECTED,
                                          long_reason));
    assert_true(telemetry_push_traj_event(tel, 8, 43, 50, LATCTL_LCM_TRAJ_EVENT_T_ACCEPTED, NULL));
    telemetry_close(tel);

    int64_t cycles[1];
    size_t n_events;
    latctl_lcm_traj_event_t events[3];
    assert_int_equal(read_log(log, cycles, 1, events, 3, &n_events), 0);
    assert_int_equal(n_events, 2);
    assert_true(events[0].utime == 7 && events[0].seq == 42 && events[0].count == 100);
    assert_int_equal(events[0].kind, LATCTL_LCM_TRAJ_EVENT_T_REJECTED);
    assert_int_equal(strlen(events[0].reason), TELEMETRY_REASON_MAX - 1u);
    assert_int_equal(strncmp(events[0].reason, long_reason, TELEMETRY_REASON_MAX - 1u), 0);
    assert_true(events[1].utime == 8 && events[1].seq == 43 && events[1].count == 50);
    assert_int_equal(events[1].kind, LATCTL_LCM_TRAJ_EVENT_T_ACCEPTED);
    assert_string_equal(events[1].reason, "");
    for (size_t i = 0; i < n_events; i++) {
        latctl_lcm_traj_event_t_decode_cleanup(&events[i]);
    }
    assert_int_equal(unlink(log), 0);
}

static void test_open_failures_say_why(void **state)
{
    (void)state;
    assert_null(telemetry_open("nosuch://x", err, sizeof err));
    assert_string_equal(err, "telemetry: LCM could not open provider 'nosuch://x'");

    libc_fault_arm(LIBC_FAULT_ALLOC, 0, ENOMEM);
    assert_null(telemetry_open("memq://", err, sizeof err));
    assert_false(libc_fault_pending(LIBC_FAULT_ALLOC));
    assert_string_equal(err, "telemetry: out of memory");

    /* no worker: LCM closed and the memory freed again (ASan's leak check) */
    libc_fault_arm(LIBC_FAULT_PTHREAD_CREATE, 0, EAGAIN);
    assert_null(telemetry_open("memq://", err, sizeof err));
    assert_false(libc_fault_pending(LIBC_FAULT_PTHREAD_CREATE));
    char want[128];
    (void)snprintf(want, sizeof want, "telemetry: cannot start the publisher thread: %s",
                   strerror(EAGAIN));
    assert_string_equal(err, want);

    telemetry_close(NULL); /* allowed, does nothing */
}

int main(void)
{
    (void)snprintf(scratch, sizeof scratch, "/tmp/test_telemetry.XXXXXX");
    if (mkdtemp(scratch) == NULL) {
        perror("mkdtemp");
        return 1;
    }
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_a_stuck_worker_fills_the_ring_and_drops_are_counted),
        cmocka_unit_test(test_refused_publishes_are_counted),
        cmocka_unit_test(test_trajectory_events_and_their_reasons),
        cmocka_unit_test(test_open_failures_say_why),
    };
    const int failed = cmocka_run_group_tests_name("telemetry", tests, NULL, NULL);
    (void)rmdir(scratch); /* left behind, with what a failed test left, when not empty */
    return failed;
}
