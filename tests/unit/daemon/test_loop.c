/*
 * test_loop.c — latctld's event loop (platform/linux/daemon/loop.h) on the host, with a Unix
 * SOCK_SEQPACKET pair standing in for the CAN socket (datagram boundaries kept, as CAN_RAW
 * keeps frames): the daemon's end is d->can.fd, the test writes input frames into the other end
 * (packed by the DBC-generated codec, tests/unit/app/app_test_frames.h) and reads the frames
 * latctld sends. A feeder thread plays the bus in lock-step (writes a sample, waits for its three
 * frames) and stops the loop with SIGTERM, which the loop reads from its signalfd.
 *
 * Covered here: one cycle per closed sample in frame mode and per tick in timer mode, bus error
 * frames and odd datagrams (BUS_ERROR), frames that cannot be sent (TX_ERROR, counted), the
 * rate-limited change log, and every way the loop's set-up or run can fail (one line naming the
 * call, EXIT_SYSTEM, descriptors closed, the final ACTIVE=0 frame still tried). The real CAN_RAW
 * socket runs in the VM (tests/python/test_latctld_cli.py).
 */
#include <errno.h>
#include <fcntl.h>
#include <linux/can/error.h>
#include <math.h>
#include <poll.h>
#include <pthread.h>
#include <setjmp.h>
#include <signal.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/resource.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cmocka.h>
#include <lcm/eventlog.h>

#include "app_test_frames.h"
#include "cli.h"
#include "fault_bits.h"
#include "loop.h"
#include "traj_shm_writer.h"
#include "vehicle_file_load.h"

#define N_PATH 200u
#define MAX_OUT 512

typedef struct {
    daemon_config_t cfg;
    daemon_t d;
    int peer;                 /**< the bus side of the pair; -1 once closed */
    char *log;
    size_t log_len;
    char traj_name[64];
    char trace_path[64];
    traj_shm_writer_t w;
    struct can_frame out[MAX_OUT]; /**< what latctld sent, in order */
    size_t n_out;
} fixture_t;

static fixture_t fx;

/** A daemon as main.c builds it (sedan, its table, a straight path), minus the CAN socket. */
static void start(daemon_trigger_t trigger, uint32_t hold_ms, bool trace)
{
    memset(&fx, 0, sizeof fx);
    fx.peer = -1;
    fx.w.fd = -1;
    daemon_config_t *c = &fx.cfg;
    c->can_iface = "test0";
    c->vehicle_path = "tables/sedan.toml";
    c->table_path = "tables/sedan.bin";
    snprintf(c->traj_name, sizeof c->traj_name, "/latctl_loop_test_%ld", (long)getpid());
    c->rate_hz = 100;
    c->trigger = trigger;
    c->engage_hold_ms = hold_ms;
    snprintf(fx.trace_path, sizeof fx.trace_path, "/tmp/latctl_loop_test_%ld.csv", (long)getpid());
    c->trace_path = trace ? fx.trace_path : NULL;
    daemon_t *d = &fx.d;
    d->cfg = c;
    d->can.fd = d->epoll_fd = d->timer_fd = d->signal_fd = -1;
    d->log = open_memstream(&fx.log, &fx.log_len);
    assert_non_null(d->log);
    d->cycle_ns = daemon_config_cycle_ns(c);
    char err[512];
    if (!vehicle_file_load(c->vehicle_path, &d->vf, err, sizeof err)) {
        fail_msg("%s", err);
    }
    if (table_load(c->table_path, &d->vf, &d->tables[0], err, sizeof err) != TABLE_LOAD_OK) {
        fail_msg("%s", err);
    }
    assert_true(trace_open(&d->trace, c->trace_path));
    (void)traj_shm_unlink(c->traj_name);
    lat_traj_point_t pts[N_PATH];
    for (unsigned i = 0; i < N_PATH; i++) {
        pts[i] = (lat_traj_point_t){0.5f * (float)i, 0.0f, 0.0f, 0.0f};
    }
    assert_int_equal(traj_shm_writer_open(&fx.w, c->traj_name, N_PATH), TRAJ_SHM_OK);
    assert_int_equal(traj_shm_writer_publish(&fx.w, pts, N_PATH, 0, 0, 0), TRAJ_SHM_OK);
    assert_true(traj_input_init(&d->traj, c->traj_name, 0, trigger == TRIGGER_TIMER, NULL));
    assert_true(app_cycle_init(&d->cycle, &d->vf, &d->tables[0].table, d->cycle_ns,
                               (int64_t)hold_ms * 1000000ll));
    int sv[2];
    assert_int_equal(socketpair(AF_UNIX, SOCK_SEQPACKET | SOCK_NONBLOCK | SOCK_CLOEXEC, 0, sv), 0);
    d->can.fd = sv[0];
    fx.peer = sv[1];
    snprintf(d->can.iface, sizeof d->can.iface, "%s", c->can_iface);
}

/** The log so far, as one string. */
static const char *log_text(void)
{
    assert_int_equal(fflush(fx.d.log), 0);
    return fx.log != NULL ? fx.log : "";
}

static int teardown(void **state)
{
    (void)state;
    daemon_t *d = &fx.d;
    loop_teardown(d);
    traj_input_close(&d->traj);
    can_socket_close(&d->can);
    if (fx.peer >= 0) {
        close(fx.peer);
    }
    for (unsigned i = 0; i < 2; i++) {
        table_image_release(&d->tables[i]);
    }
    (void)trace_close(&d->trace);
    fclose(d->log);
    free(fx.log);
    traj_shm_writer_close(&fx.w);
    (void)traj_shm_unlink(fx.cfg.traj_name);
    (void)unlink(fx.trace_path);
    /* what the loop blocked, for the next test's own loop_setup */
    sigset_t set;
    sigemptyset(&set);
    sigaddset(&set, SIGINT);
    sigaddset(&set, SIGTERM);
    sigaddset(&set, SIGHUP);
    (void)sigprocmask(SIG_UNBLOCK, &set, NULL);
    return 0;
}

static void put(const test_frame_t *f)
{
    struct can_frame c;
    memset(&c, 0, sizeof c);
    c.can_id = f->id;
    c.len = f->len;
    memcpy(c.data, f->data, 8);
    assert_int_equal(write(fx.peer, &c, sizeof c), (ssize_t)sizeof c);
}

static void put_raw(const void *bytes, size_t n)
{
    assert_int_equal(write(fx.peer, bytes, n), (ssize_t)n);
}

/** Sample k of a car 0.5 m left of the path at 10 m/s, engaged, EPS ACTIVE. */
static void put_sample(unsigned k, bool corrupt_xy)
{
    const uint8_t c = (uint8_t)(k % 16u);
    const test_frame_t frames[6] = {
        test_vehicle_speed(10.0, 0.0, c, false),
        test_yaw_rate(0.0, c, false),
        test_steering_status(0.0, 0.0, 2u, c, false),
        test_adas_request(true, c, false),
        test_pose_xy(0.1 * (double)k, 0.5, c, corrupt_xy),
        test_pose_heading(0.0, c, false),
    };
    for (unsigned i = 0; i < 6; i++) {
        put(&frames[i]);
    }
}

/** Read what latctld sent until `n_out` frames in all; false on a 10 s silence. */
static bool collect(size_t n_out)
{
    while (fx.n_out < n_out && fx.n_out < MAX_OUT) {
        struct pollfd p = {.fd = fx.peer, .events = POLLIN};
        if (poll(&p, 1, 10000) != 1) {
            return false;
        }
        const ssize_t n = read(fx.peer, &fx.out[fx.n_out], sizeof fx.out[0]);
        if (n == (ssize_t)sizeof fx.out[0]) {
            fx.n_out++;
        }
    }
    return true;
}

/** Read what is still queued (after loop_run: everything it sent, the final frame last). */
static void collect_rest(void)
{
    while (fx.n_out < MAX_OUT &&
           read(fx.peer, &fx.out[fx.n_out], sizeof fx.out[0]) == (ssize_t)sizeof fx.out[0]) {
        fx.n_out++;
    }
}

/* ---- the feeder thread: a script of samples and bus events, then SIGTERM ---------------- */

typedef enum { STEP_SAMPLE, STEP_CORRUPT_SAMPLE, STEP_ERROR_FRAME, STEP_SHORT_DATAGRAM,
               STEP_WAIT_TICKS, STEP_INTERRUPT, STEP_PUBLISH_NAN, STEP_SIGHUP } step_kind_t;

typedef struct {
    step_kind_t kind;
    canid_t err_class;  /**< STEP_ERROR_FRAME */
    uint8_t err_ctrl;
} step_t;

typedef struct {
    pthread_t main_thread;
    const step_t *steps;
    size_t n_steps;
    size_t ticks;       /**< STEP_WAIT_TICKS: cycles to wait for */
    bool ok;
} feeder_t;

static volatile sig_atomic_t interrupted;

static void on_sigusr1(int sig)
{
    (void)sig;
    interrupted = 1;
}

static void *feeder(void *arg)
{
    feeder_t *f = arg;
    f->ok = true;
    unsigned k = 0;
    for (size_t i = 0; i < f->n_steps && f->ok; i++) {
        const step_t *s = &f->steps[i];
        switch (s->kind) {
        case STEP_SAMPLE:
        case STEP_CORRUPT_SAMPLE:
            put_sample(k++, s->kind == STEP_CORRUPT_SAMPLE);
            f->ok = collect(fx.n_out + 3u); /* its cycle's three frames */
            break;
        case STEP_ERROR_FRAME: {
            struct can_frame e;
            memset(&e, 0, sizeof e);
            e.can_id = CAN_ERR_FLAG | s->err_class;
            e.len = CAN_ERR_DLC;
            e.data[1] = s->err_ctrl;
            put_raw(&e, sizeof e);
            break;
        }
        case STEP_SHORT_DATAGRAM:
            put_raw("\x03\x01\x00\x00\x08\x00\x00\x00", 8);
            break;
        case STEP_WAIT_TICKS:
            f->ok = collect(fx.n_out + 3u * f->ticks);
            break;
        case STEP_INTERRUPT: /* a handled signal while the loop waits: epoll_wait's EINTR */
            pthread_kill(f->main_thread, SIGUSR1);
            break;
        case STEP_SIGHUP: /* reload the gain table */
            pthread_kill(f->main_thread, SIGHUP);
            break;
        case STEP_PUBLISH_NAN: { /* the planner publishes a path with a NaN in it */
            lat_traj_point_t pts[N_PATH];
            for (unsigned j = 0; j < N_PATH; j++) {
                pts[j] = (lat_traj_point_t){0.5f * (float)j, 0.0f, 0.0f, 0.0f};
            }
            pts[5].y_m = NAN;
            f->ok = traj_shm_writer_publish(&fx.w, pts, N_PATH, 0, 0, 0) == TRAJ_SHM_OK;
            break;
        }
        }
    }
    pthread_kill(f->main_thread, SIGTERM);
    return NULL;
}

/** loop_setup, the feeder running `steps`, loop_run; returns loop_run's status. */
static int run_script(const step_t *steps, size_t n_steps, size_t ticks)
{
    assert_true(loop_setup(&fx.d));
    feeder_t f = {pthread_self(), steps, n_steps, ticks, false};
    pthread_t t;
    assert_int_equal(pthread_create(&t, NULL, feeder, &f), 0);
    const int status = loop_run(&fx.d);
    assert_int_equal(pthread_join(t, NULL), 0);
    assert_true(f.ok);
    collect_rest();
    return status;
}

/* ---- checks on what was sent ---------------------------------------------------------------- */

/** Cycle k's LATCTL_STATUS (the frames go STEERING_CMD, LATCTL_STATUS, ENGAGE_STATUS). */
static test_status_t status_of(size_t k)
{
    assert_true(3u * k + 2u < fx.n_out);
    const struct can_frame *s = &fx.out[3u * k + 1u];
    assert_int_equal(s->can_id, LATCTL_LATCTL_STATUS_FRAME_ID);
    const test_status_t st = test_unpack_status(s->data);
    assert_true(st.crc_ok);
    return st;
}

static void expect_cycles_then_final(size_t cycles)
{
    assert_int_equal(fx.n_out, 3u * cycles + 1u);
    for (size_t k = 0; k < cycles; k++) {
        assert_int_equal(fx.out[3u * k].can_id, LATCTL_STEERING_CMD_FRAME_ID);
        assert_int_equal(fx.out[3u * k + 1u].can_id, LATCTL_LATCTL_STATUS_FRAME_ID);
        assert_int_equal(fx.out[3u * k + 2u].can_id, LATCTL_LATCTL_ENGAGE_STATUS_FRAME_ID);
        const test_steering_t cmd = test_unpack_steering(fx.out[3u * k].data);
        assert_true(cmd.crc_ok);
        assert_int_equal(cmd.counter, k % 16u);
        assert_int_equal(status_of(k).counter, k % 16u);
    }
    const test_steering_t final = test_unpack_steering(fx.out[3u * cycles].data);
    assert_int_equal(fx.out[3u * cycles].can_id, LATCTL_STEERING_CMD_FRAME_ID);
    assert_true(final.crc_ok);
    assert_int_equal(final.active, 0);
    assert_int_equal(final.counter, cycles % 16u);
}

static void expect_in_log(const char *text)
{
    if (strstr(log_text(), text) == NULL) {
        fail_msg("not in the log: '%s'\nlog:\n%s", text, log_text());
    }
}

/* ---- frame mode ------------------------------------------------------------------------------ */

static void test_frame_mode_runs_one_cycle_per_closed_sample(void **state)
{
    (void)state;
    start(TRIGGER_FRAME, 30, true);
    const step_t steps[] = {{STEP_SAMPLE, 0, 0}, {STEP_SAMPLE, 0, 0}, {STEP_SAMPLE, 0, 0},
                            {STEP_SAMPLE, 0, 0}, {STEP_SAMPLE, 0, 0}, {STEP_SAMPLE, 0, 0}};
    assert_int_equal(run_script(steps, 6, 0), 0);
    expect_cycles_then_final(6);
    /* READY for the 30 ms hold (3 cycles), then ACTIVE, 0.5 m left of the path (geometry) */
    for (size_t k = 0; k < 6; k++) {
        const test_status_t st = status_of(k);
        assert_int_equal(st.state, k < 3 ? CAN_STATE_READY : CAN_STATE_ACTIVE);
        assert_int_equal(st.faults, 0);
        assert_float_equal(st.lat_error_m, 0.5, 1.5e-3);
        assert_int_equal(test_unpack_steering(fx.out[3u * k].data).active, k < 3 ? 0 : 1);
    }
    expect_in_log("latctld: t=0.000 s INIT -> READY (ENGAGE_HOLD)\n");
    expect_in_log("latctld: t=0.030 s READY -> ACTIVE\n");
    expect_in_log("latctld: stopped after 6 cycles: 36 frames used, 0 rejected, 0 unpaired pose "
                  "halves, 0 rx queue drops, 0 tx errors\n");
    expect_in_log("latctld: cycle compute (shm poll to frames sent) over 6 cycles: mean ");
    assert_null(strstr(log_text(), "wake latency")); /* frame mode: no ticks */
    /* the trace: one row per cycle on the sample clock, the state sent */
    assert_true(trace_close(&fx.d.trace));
    FILE *f = fopen(fx.trace_path, "r");
    assert_non_null(f);
    char line[1024];
    assert_non_null(fgets(line, sizeof line, f)); /* header */
    for (unsigned k = 0; k < 6; k++) {
        assert_non_null(fgets(line, sizeof line, f));
        double t = -1;
        unsigned st = 99, faults = 99;
        assert_int_equal(sscanf(line, "%lf,%u,%u,", &t, &st, &faults), 3);
        assert_true(fabs(t - 0.01 * (double)k) < 1e-9);
        assert_int_equal(st, status_of(k).state);
        assert_int_equal(faults, 0);
    }
    assert_null(fgets(line, sizeof line, f));
    fclose(f);
}

static void test_error_frames_and_odd_datagrams_are_bus_errors(void **state)
{
    (void)state;
    start(TRIGGER_FRAME, 0, false);
    const step_t steps[] = {
        {STEP_SAMPLE, 0, 0},
        {STEP_ERROR_FRAME, CAN_ERR_BUSOFF, 0}, {STEP_SAMPLE, 0, 0},          /* 1: degraded */
        {STEP_ERROR_FRAME, CAN_ERR_LOSTARB, 0}, {STEP_SAMPLE, 0, 0},         /* 2: still */
        {STEP_ERROR_FRAME, CAN_ERR_RESTARTED, 0}, {STEP_SAMPLE, 0, 0},       /* 3: recovered */
        {STEP_ERROR_FRAME, CAN_ERR_CRTL, CAN_ERR_CRTL_TX_PASSIVE}, {STEP_SAMPLE, 0, 0}, /* 4 */
        {STEP_ERROR_FRAME, CAN_ERR_CRTL, CAN_ERR_CRTL_ACTIVE}, {STEP_SAMPLE, 0, 0},     /* 5 */
        {STEP_SHORT_DATAGRAM, 0, 0}, {STEP_SAMPLE, 0, 0},                    /* 6: this cycle */
        {STEP_SAMPLE, 0, 0},                                                  /* 7: clear */
    };
    assert_int_equal(run_script(steps, sizeof steps / sizeof steps[0], 0), 0);
    expect_cycles_then_final(8);
    const bool bus_error[8] = {false, true, true, false, true, false, true, false};
    for (size_t k = 0; k < 8; k++) {
        const test_status_t st = status_of(k);
        assert_int_equal((st.faults & FAULT_BUS_ERROR) != 0, bus_error[k]);
        if (bus_error[k]) {
            assert_int_equal(st.state, CAN_STATE_FAULT);
        } else {
            assert_int_not_equal(st.state, CAN_STATE_FAULT);
        }
    }
    expect_in_log("fault +BUS_ERROR");
    /* error frames and the odd datagram are no frames used nor rejected */
    expect_in_log("latctld: stopped after 8 cycles: 48 frames used, 0 rejected, ");
}

static void test_a_flapping_fault_is_rate_limited_in_the_log(void **state)
{
    (void)state;
    start(TRIGGER_FRAME, 0, false);
    /* every third POSE_XY fails its CRC (so the counter's leaky bucket stays below its fault:
     * one skip, one good frame): a FAULT every third cycle for 0.9 s of sample clock */
    enum { N = 90 };
    step_t steps[N];
    for (size_t k = 0; k < N; k++) {
        steps[k] = (step_t){(k % 3u) == 2u ? STEP_CORRUPT_SAMPLE : STEP_SAMPLE, 0, 0};
    }
    assert_int_equal(run_script(steps, N, 0), 0);
    expect_cycles_then_final(N);
    size_t changes = 0;
    unsigned last_state = CAN_STATE_INIT;
    for (size_t k = 0; k < N; k++) {
        const test_status_t st = status_of(k);
        if ((k % 3u) == 2u) {
            assert_int_equal(st.state, CAN_STATE_FAULT);
            assert_int_equal(st.faults, FAULT_CHECKSUM_ERROR);
        } else {
            assert_int_not_equal(st.state, CAN_STATE_FAULT);
        }
        changes += st.state != last_state;
        last_state = st.state;
    }
    /* burst 20 lines, then 10 a second on the sample clock: at most 20 + 9 lines in 0.9 s */
    size_t lines = 0, suppressed = 0;
    for (const char *p = log_text(); (p = strstr(p, "latctld: t=")) != NULL; p++) {
        lines++;
        const char *eol = strchr(p, '\n');
        const char *s = strstr(p, " change lines suppressed]");
        if (s != NULL && s < eol) {
            const char *b = s;
            while (b > p && b[-1] != '[') {
                b--;
            }
            suppressed += strtoul(b, NULL, 10);
        }
    }
    assert_true(changes > 40);
    assert_true(lines >= 20 && lines <= 29);
    /* a change not told is counted in the next line told (the last few may still wait) */
    assert_true(suppressed > 0 && lines + suppressed <= changes);
    expect_in_log("fault +CHECKSUM_ERROR (");
    expect_in_log("latctld: stopped after 90 cycles: 510 frames used, 30 rejected, ");
}

static void test_frames_that_cannot_be_sent_are_tx_errors(void **state)
{
    (void)state;
    start(TRIGGER_FRAME, 0, true);
    assert_true(loop_setup(&fx.d));
    put_sample(0, false);
    put_sample(1, false);
    close(fx.peer); /* the bus is gone; what was queued can still be read */
    fx.peer = -1;
    void (*old)(int) = signal(SIGPIPE, SIG_IGN);
    assert_int_equal(raise(SIGTERM), 0); /* blocked: waits in the signalfd */
    const int status = loop_run(&fx.d);
    signal(SIGPIPE, old);
    assert_int_equal(status, 0);
    expect_in_log("latctld: final ACTIVE=0 STEERING_CMD not sent: Broken pipe\n");
    expect_in_log("latctld: stopped after 2 cycles: 12 frames used, 0 rejected, 0 unpaired pose "
                  "halves, 0 rx queue drops, 6 tx errors\n");
    /* the cycle after a failed send reports TX_ERROR (the trace has what could not be sent) */
    assert_true(trace_close(&fx.d.trace));
    FILE *f = fopen(fx.trace_path, "r");
    assert_non_null(f);
    char line[1024];
    assert_non_null(fgets(line, sizeof line, f));
    unsigned faults[2];
    for (unsigned k = 0; k < 2; k++) {
        double t;
        unsigned st;
        assert_non_null(fgets(line, sizeof line, f));
        assert_int_equal(sscanf(line, "%lf,%u,%u,", &t, &st, &faults[k]), 3);
    }
    fclose(f);
    assert_int_equal(faults[0] & FAULT_TX_ERROR, 0);
    assert_int_equal(faults[1] & FAULT_TX_ERROR, FAULT_TX_ERROR);
}

static void test_telemetry_has_every_cycle_and_each_trajectory_event(void **state)
{
    (void)state;
    start(TRIGGER_FRAME, 0, false);
    /* trajectories go stale 25 ms (sample clock) after the cycle that took them */
    traj_input_close(&fx.d.traj);
    assert_true(traj_input_init(&fx.d.traj, fx.cfg.traj_name, 25000000ll, false, NULL));
    char path[96], url[128], err[256];
    snprintf(path, sizeof path, "/tmp/latctl_loop_test_%ld.lcmlog", (long)getpid());
    snprintf(url, sizeof url, "file://%s?mode=w", path);
    fx.d.telemetry = telemetry_open(url, err, sizeof err);
    if (fx.d.telemetry == NULL) {
        fail_msg("%s", err);
    }
    const step_t steps[] = {{STEP_SAMPLE, 0, 0}, {STEP_PUBLISH_NAN, 0, 0}, {STEP_SAMPLE, 0, 0},
                            {STEP_SAMPLE, 0, 0}, {STEP_SAMPLE, 0, 0}, {STEP_SAMPLE, 0, 0}};
    assert_int_equal(run_script(steps, 6, 0), 0);
    telemetry_close(fx.d.telemetry); /* drains the ring into the log */
    fx.d.telemetry = NULL;
    expect_cycles_then_final(5);

    lcm_eventlog_t *log = lcm_eventlog_create(path, "r");
    assert_non_null(log);
    size_t n_cycles = 0, n_traj = 0;
    latctl_lcm_traj_event_t ev[4];
    lcm_eventlog_event_t *e;
    while ((e = lcm_eventlog_read_next_event(log)) != NULL) {
        if (strcmp(e->channel, TELEMETRY_CHANNEL_CYCLE) == 0) {
            latctl_lcm_cycle_t c;
            assert_true(latctl_lcm_cycle_t_decode(e->data, 0, (int)e->datalen, &c) > 0);
            assert_int_equal(c.cycle, (int64_t)n_cycles);
            const test_status_t st = status_of(n_cycles);
            assert_int_equal(c.state, st.state);
            assert_int_equal(c.faults, st.faults);
            /* the core ran while the trajectory was fresh (cycles 0..2), not once it was stale */
            assert_int_equal(c.match_index >= 0, n_cycles < 3);
            latctl_lcm_cycle_t_decode_cleanup(&c);
            n_cycles++;
        } else {
            assert_string_equal(e->channel, TELEMETRY_CHANNEL_TRAJ);
            assert_true(n_traj < 4);
            assert_true(latctl_lcm_traj_event_t_decode(e->data, 0, (int)e->datalen,
                                                       &ev[n_traj]) > 0);
            n_traj++;
        }
        lcm_eventlog_free_event(e);
    }
    lcm_eventlog_destroy(log);
    (void)unlink(path);
    assert_int_equal(n_cycles, 5);
    assert_int_equal(n_traj, 3);
    /* accepted (cycle 0), the NaN publish rejected (cycle 1, the path kept), stale (cycle 3) */
    assert_int_equal(ev[0].kind, LATCTL_LCM_TRAJ_EVENT_T_ACCEPTED);
    assert_int_equal(ev[0].count, (int32_t)N_PATH);
    assert_string_equal(ev[0].reason, "");
    assert_int_equal(ev[1].kind, LATCTL_LCM_TRAJ_EVENT_T_REJECTED);
    assert_int_equal(ev[1].seq, ev[0].seq + 2); /* the writer's seqlock: +2 per publish */
    assert_int_equal(ev[1].count, 0);
    assert_string_equal(ev[1].reason, traj_shm_status_name(TRAJ_SHM_NONFINITE));
    assert_int_equal(ev[2].kind, LATCTL_LCM_TRAJ_EVENT_T_STALE);
    assert_int_equal(ev[2].seq, ev[0].seq); /* the trajectory that went stale: the good one */
    assert_int_equal(ev[2].count, (int32_t)N_PATH);
    for (size_t i = 0; i < n_traj; i++) {
        latctl_lcm_traj_event_t_decode_cleanup(&ev[i]);
    }
    assert_int_equal(status_of(1).faults, FAULT_TRAJ_INVALID);
    assert_int_equal(status_of(3).faults & FAULT_TRAJ_STALE, FAULT_TRAJ_STALE);
}

static const step_t RELOAD_STEPS[] = {{STEP_SAMPLE, 0, 0}, {STEP_SIGHUP, 0, 0},
                                       {STEP_SAMPLE, 0, 0}, {STEP_SAMPLE, 0, 0}};

static void test_sighup_swaps_in_a_table_that_loads(void **state)
{
    (void)state;
    start(TRIGGER_FRAME, 0, false);
    const void *first = fx.d.tables[0].map;
    assert_int_equal(run_script(RELOAD_STEPS, 4, 0), 0);
    expect_cycles_then_final(3);
    char line[160];
    snprintf(line, sizeof line,
             "latctld: SIGHUP: table 'tables/sedan.bin' reloaded (file, %u rows)\n",
             (unsigned)fx.d.tables[1].table.n_rows);
    expect_in_log(line);
    assert_int_equal(fx.d.table_active, 1);
    assert_non_null(fx.d.tables[1].map);
    assert_ptr_not_equal(fx.d.tables[1].map, first);
    assert_null(fx.d.tables[0].map); /* the old image released */
    for (size_t k = 0; k < 3; k++) {
        assert_int_equal(status_of(k).faults, 0); /* steering never lost its table */
    }
}

static void test_sighup_keeps_the_table_when_the_new_one_does_not_load(void **state)
{
    (void)state;
    start(TRIGGER_FRAME, 0, false);
    fx.cfg.table_path = "/nonexistent/sedan.bin"; /* the file went away since start */
    const void *in_use = fx.d.tables[0].map;
    assert_int_equal(run_script(RELOAD_STEPS, 4, 0), 0);
    expect_cycles_then_final(3);
    expect_in_log("latctld: SIGHUP: table reload failed, keeping the table in use: table: "
                  "/nonexistent/sedan.bin");
    assert_int_equal(fx.d.table_active, 0);
    assert_ptr_equal(fx.d.tables[0].map, in_use);
    assert_null(fx.d.tables[1].map);
    for (size_t k = 0; k < 3; k++) {
        assert_int_equal(status_of(k).faults, 0);
    }
}

/* ---- timer mode ------------------------------------------------------------------------------ */

static void test_timer_mode_runs_a_cycle_per_tick(void **state)
{
    (void)state;
    start(TRIGGER_TIMER, 500, false);
    struct sigaction sa, old;
    memset(&sa, 0, sizeof sa);
    sa.sa_handler = on_sigusr1; /* no SA_RESTART: epoll_wait returns EINTR */
    sigemptyset(&sa.sa_mask);
    assert_int_equal(sigaction(SIGUSR1, &sa, &old), 0);
    interrupted = 0;
    const step_t steps[] = {{STEP_WAIT_TICKS, 0, 0}, {STEP_INTERRUPT, 0, 0},
                            {STEP_WAIT_TICKS, 0, 0}};
    assert_int_equal(run_script(steps, 3, 3), 0);
    assert_int_equal(sigaction(SIGUSR1, &old, NULL), 0);
    assert_true(interrupted);
    /* no input ever: INIT, every stream timed out, each tick still sends its three frames; a
     * tick this busy machine let pass is CYCLE_OVERRUN, a fault of its own: FAULT */
    assert_true(fx.n_out >= 3u * 6u + 1u && fx.n_out % 3u == 1u);
    expect_cycles_then_final((fx.n_out - 1u) / 3u);
    for (size_t k = 0; k < (fx.n_out - 1u) / 3u; k++) {
        const test_status_t st = status_of(k);
        const bool overrun = (st.faults & FAULT_CYCLE_OVERRUN) != 0;
        assert_int_equal(st.state, overrun ? CAN_STATE_FAULT : CAN_STATE_INIT);
        assert_int_equal(st.faults & FAULT_SPEED_TIMEOUT, FAULT_SPEED_TIMEOUT);
    }
    char line[64];
    snprintf(line, sizeof line, "latctld: wake latency over %zu cycles: mean ",
             (fx.n_out - 1u) / 3u);
    expect_in_log(line);
}

/* ---- failures -------------------------------------------------------------------------------- */

static void expect_loop_fds_closed(void)
{
    assert_int_equal(fx.d.epoll_fd, -1);
    assert_int_equal(fx.d.timer_fd, -1);
    assert_int_equal(fx.d.signal_fd, -1);
}

static void test_a_descriptor_epoll_refuses_fails_the_setup(void **state)
{
    (void)state;
    start(TRIGGER_FRAME, 0, false);
    FILE *regular = tmpfile(); /* regular files cannot be polled: EPERM */
    assert_non_null(regular);
    const int can_fd = fx.d.can.fd;
    fx.d.can.fd = fileno(regular);
    assert_false(loop_setup(&fx.d));
    fx.d.can.fd = can_fd;
    fclose(regular);
    assert_string_equal(log_text(), "latctld: epoll_ctl: Operation not permitted\n");
    expect_loop_fds_closed();
}

/** loop_setup with only `free_fds` descriptors left below the limit. */
static bool setup_with_free_fds(int free_fds)
{
    int probe[4];
    for (int i = 0; i < 4; i++) {
        probe[i] = dup(0);
        assert_true(probe[i] >= 0);
    }
    for (int i = 0; i < 4; i++) {
        close(probe[i]);
    }
    /* the lowest free descriptors, in the order the kernel hands them out */
    assert_true(probe[1] == probe[0] + 1 && probe[2] == probe[0] + 2);
    struct rlimit old, lim;
    assert_int_equal(getrlimit(RLIMIT_NOFILE, &old), 0);
    lim = old;
    lim.rlim_cur = (rlim_t)(probe[0] + free_fds);
    assert_int_equal(setrlimit(RLIMIT_NOFILE, &lim), 0);
    const bool ok = loop_setup(&fx.d);
    assert_int_equal(setrlimit(RLIMIT_NOFILE, &old), 0);
    return ok;
}

static void test_running_out_of_descriptors_names_the_call(void **state)
{
    (void)state;
    start(TRIGGER_TIMER, 0, false);
    static const char *const want[3] = {
        "latctld: signalfd: Too many open files\n",
        "latctld: epoll_create1: Too many open files\n",
        "latctld: timerfd_create: Too many open files\n",
    };
    for (int free_fds = 0; free_fds < 3; free_fds++) {
        const long before = ftell(fx.d.log);
        assert_false(setup_with_free_fds(free_fds));
        assert_string_equal(log_text() + before, want[free_fds]);
        expect_loop_fds_closed();
    }
    assert_true(setup_with_free_fds(3)); /* signalfd, epoll and timer: enough */
}

static void test_a_failing_wait_ends_the_loop_with_exit_3_and_the_final_frame(void **state)
{
    (void)state;
    start(TRIGGER_FRAME, 0, false);
    assert_true(loop_setup(&fx.d));
    close(fx.d.epoll_fd);
    fx.d.epoll_fd = -1;
    assert_int_equal(loop_run(&fx.d), EXIT_SYSTEM);
    expect_in_log("latctld: epoll_wait: Bad file descriptor\n");
    expect_in_log("latctld: stopped after 0 cycles: 0 frames used");
    assert_true(collect(1));
    expect_cycles_then_final(0);
}

static void test_a_timer_that_cannot_be_armed_ends_the_loop(void **state)
{
    (void)state;
    start(TRIGGER_TIMER, 0, false);
    assert_true(loop_setup(&fx.d));
    close(fx.d.timer_fd);
    fx.d.timer_fd = -1;
    assert_int_equal(loop_run(&fx.d), EXIT_SYSTEM);
    expect_in_log("latctld: timerfd_settime: Bad file descriptor\n");
    assert_true(collect(1));
    expect_cycles_then_final(0);
}

static void test_a_receive_error_other_than_a_bus_one_is_fatal(void **state)
{
    (void)state;
    start(TRIGGER_FRAME, 0, false);
    int pipe_fds[2];
    assert_int_equal(pipe(pipe_fds), 0); /* readable, but not a socket: ENOTSOCK */
    assert_int_equal(write(pipe_fds[1], "x", 1), 1);
    const int can_fd = fx.d.can.fd;
    fx.d.can.fd = pipe_fds[0];
    assert_true(loop_setup(&fx.d));
    assert_int_equal(loop_run(&fx.d), EXIT_SYSTEM);
    fx.d.can.fd = can_fd;
    close(pipe_fds[0]);
    close(pipe_fds[1]);
    expect_in_log("latctld: CAN receive on 'test0': Socket operation on non-socket\n");
    /* the read end of a pipe takes no write */
    expect_in_log("latctld: final ACTIVE=0 STEERING_CMD not sent: Bad file descriptor\n");
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test_teardown(test_frame_mode_runs_one_cycle_per_closed_sample, teardown),
        cmocka_unit_test_teardown(test_error_frames_and_odd_datagrams_are_bus_errors, teardown),
        cmocka_unit_test_teardown(test_a_flapping_fault_is_rate_limited_in_the_log, teardown),
        cmocka_unit_test_teardown(test_frames_that_cannot_be_sent_are_tx_errors, teardown),
        cmocka_unit_test_teardown(test_telemetry_has_every_cycle_and_each_trajectory_event,
                                  teardown),
        cmocka_unit_test_teardown(test_sighup_swaps_in_a_table_that_loads, teardown),
        cmocka_unit_test_teardown(test_sighup_keeps_the_table_when_the_new_one_does_not_load,
                                  teardown),
        cmocka_unit_test_teardown(test_timer_mode_runs_a_cycle_per_tick, teardown),
        cmocka_unit_test_teardown(test_a_descriptor_epoll_refuses_fails_the_setup, teardown),
        cmocka_unit_test_teardown(test_running_out_of_descriptors_names_the_call, teardown),
        cmocka_unit_test_teardown(test_a_failing_wait_ends_the_loop_with_exit_3_and_the_final_frame,
                                  teardown),
        cmocka_unit_test_teardown(test_a_timer_that_cannot_be_armed_ends_the_loop, teardown),
        cmocka_unit_test_teardown(test_a_receive_error_other_than_a_bus_one_is_fatal, teardown),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
