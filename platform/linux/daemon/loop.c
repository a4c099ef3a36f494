/* loop.c — the epoll loop: CAN in, cycles, frames out, signals (see loop.h). */
#include "loop.h"

#include <errno.h>
#include <math.h>
#include <signal.h>
#include <string.h>
#include <sys/epoll.h>
#include <sys/signalfd.h>
#include <sys/timerfd.h>
#include <unistd.h>

#include "cli.h"
#include "cycle_telemetry.h"
#include "daemon_clock.h"
#include "fault_bits.h"

enum { EV_CAN = 1, EV_TIMER = 2, EV_SIGNAL = 3 };

/** Trace rows between flushes: about once a second at 100 Hz. */
#define TRACE_FLUSH_ROWS 100u

/** Change lines allowed per second (token bucket, burst 20), so a flapping fault cannot flood. */
#define LOG_TOKENS_PER_S 10
#define LOG_TOKENS_MAX 20

/** What the loop carries between wake-ups. */
typedef struct {
    bool bus_degraded;        /**< an error frame said passive/bus-off, not yet recovered */
    uint16_t pending;         /**< bits found since the last cycle (TX_ERROR, BUS_ERROR, ...) */
    int64_t rt_to_mono_ns;    /**< CLOCK_MONOTONIC − CLOCK_REALTIME at this wake-up */
    uint64_t samples;         /**< frame mode: closed samples so far */
    uint64_t ticks;           /**< timer mode: expirations so far */
    int64_t first_tick_ns;    /**< timer mode: ideal time of tick 0 */
    can_latctl_state_t last_state;
    can_inactive_reason_t last_reason; /**< INACTIVE_REASON of the previous cycle */
    uint16_t logged_faults;   /**< faults named by the last line printed */
    uint16_t last_faults;     /**< FAULTS of the previous cycle (telemetry's stale edge) */
    int log_tokens;
    int64_t log_refill_ns;
    uint32_t log_suppressed;
    uint32_t tx_errors;
    uint32_t cycles;
    bool stop;
} loop_state_t;

static bool add_fd(daemon_t *d, int fd, uint64_t tag)
{
    struct epoll_event ev = {.events = EPOLLIN, .data.u64 = tag};
    return epoll_ctl(d->epoll_fd, EPOLL_CTL_ADD, fd, &ev) == 0;
}

static bool setup_fail(daemon_t *d, const char *what)
{
    (void)fprintf(d->log, "latctld: %s: %s\n", what, strerror(errno));
    loop_teardown(d);
    return false;
}

bool loop_setup(daemon_t *d)
{
    d->epoll_fd = d->timer_fd = d->signal_fd = -1;
    sigset_t set;
    sigemptyset(&set);
    sigaddset(&set, SIGINT);
    sigaddset(&set, SIGTERM);
    sigaddset(&set, SIGHUP);
    if (sigprocmask(SIG_BLOCK, &set, NULL) != 0) {
        return setup_fail(d, "sigprocmask");
    }
    d->signal_fd = signalfd(-1, &set, SFD_NONBLOCK | SFD_CLOEXEC);
    if (d->signal_fd < 0) {
        return setup_fail(d, "signalfd");
    }
    d->epoll_fd = epoll_create1(EPOLL_CLOEXEC);
    if (d->epoll_fd < 0) {
        return setup_fail(d, "epoll_create1");
    }
    if (!add_fd(d, d->signal_fd, EV_SIGNAL) || !add_fd(d, d->can.fd, EV_CAN)) {
        return setup_fail(d, "epoll_ctl");
    }
    if (d->cfg->trigger == TRIGGER_TIMER) {
        d->timer_fd = timerfd_create(CLOCK_MONOTONIC, TFD_NONBLOCK | TFD_CLOEXEC);
        if (d->timer_fd < 0) {
            return setup_fail(d, "timerfd_create");
        }
        if (!add_fd(d, d->timer_fd, EV_TIMER)) {
            return setup_fail(d, "epoll_ctl");
        }
    }
    return true;
}

void loop_teardown(daemon_t *d)
{
    int *fds[] = {&d->timer_fd, &d->signal_fd, &d->epoll_fd};
    for (size_t i = 0; i < sizeof fds / sizeof fds[0]; i++) {
        if (*fds[i] >= 0) {
            close(*fds[i]);
            *fds[i] = -1;
        }
    }
}

/** Arm the periodic timer with absolute ticks, the first one cycle from now. */
static bool arm_timer(daemon_t *d, loop_state_t *ls)
{
    ls->first_tick_ns = daemon_clock_ns(CLOCK_MONOTONIC) + d->cycle_ns;
    const struct itimerspec its = {
        .it_interval = {.tv_sec = d->cycle_ns / 1000000000LL,
                        .tv_nsec = d->cycle_ns % 1000000000LL},
        .it_value = {.tv_sec = ls->first_tick_ns / 1000000000LL,
                     .tv_nsec = ls->first_tick_ns % 1000000000LL},
    };
    return timerfd_settime(d->timer_fd, TFD_TIMER_ABSTIME, &its, NULL) == 0;
}

/** The daemon-clock time of now (frame mode: the sample being assembled). */
static int64_t clock_now(const daemon_t *d, const loop_state_t *ls)
{
    return d->cfg->trigger == TRIGGER_FRAME ? (int64_t)ls->samples * d->cycle_ns
                                            : daemon_clock_ns(CLOCK_MONOTONIC);
}

static bool may_log(loop_state_t *ls, int64_t now_ns)
{
    const int64_t refill = (now_ns - ls->log_refill_ns) * LOG_TOKENS_PER_S / 1000000000LL;
    if (refill > 0) {
        ls->log_tokens = ls->log_tokens + (int)refill > LOG_TOKENS_MAX ? LOG_TOKENS_MAX
                                                                       : ls->log_tokens + (int)refill;
        ls->log_refill_ns = now_ns;
    }
    if (ls->log_tokens == 0) {
        ls->log_suppressed++;
        return false;
    }
    ls->log_tokens--;
    return true;
}

/**
 * One line when the state or the inactive reason (named in brackets) changed, or a bit rose that
 * the last line printed did not name; the line names the bits raised and cleared since that
 * line. So a flapping bit is told once, and a bit that only cleared is told with the next state
 * change, which is what an operator awaits.
 */
static void log_change(daemon_t *d, loop_state_t *ls, const app_cycle_output_t *out, int64_t now_ns)
{
    const uint16_t raised = (uint16_t)(out->faults & ~ls->logged_faults);
    const uint16_t cleared = (uint16_t)(ls->logged_faults & ~out->faults);
    const can_latctl_state_t was = ls->last_state;
    const bool reason_changed = out->reason != ls->last_reason;
    ls->last_reason = out->reason;
    if (out->state == was && raised == 0 && !reason_changed) {
        return;
    }
    ls->last_state = out->state;
    if (!may_log(ls, now_ns)) {
        return;
    }
    ls->logged_faults = out->faults;
    char up[256], down[256];
    (void)fprintf(d->log, "latctld: t=%.3f s %s", (double)(now_ns - ls->first_tick_ns) * 1e-9,
                  latctl_state_name(was));
    if (out->state != was) {
        (void)fprintf(d->log, " -> %s", latctl_state_name(out->state));
    }
    if (out->reason != CAN_REASON_NONE) {
        (void)fprintf(d->log, " (%s)", app_engage_reason_name(out->reason));
    }
    if (raised != 0) {
        (void)fprintf(d->log, ", fault +%s", app_fault_bits_format(raised, up, sizeof up));
    }
    if (cleared != 0) {
        (void)fprintf(d->log, ", cleared %s", app_fault_bits_format(cleared, down, sizeof down));
    }
    if ((raised & (FAULT_CHECKSUM_ERROR | FAULT_RANGE_ERROR | FAULT_COUNTER_ERROR)) != 0 &&
        d->cycle.rx.last_problem[0] != '\0') {
        (void)fprintf(d->log, " (%s)", d->cycle.rx.last_problem);
    }
    if (ls->log_suppressed != 0) {
        (void)fprintf(d->log, " [%u change lines suppressed]", (unsigned)ls->log_suppressed);
        ls->log_suppressed = 0;
    }
    (void)fputc('\n', d->log);
}

/* The app's frame as SocketCAN's (the app knows no Linux header). */
static struct can_frame socketcan_frame(const app_frame_t *f)
{
    struct can_frame c;
    memset(&c, 0, sizeof c);
    c.can_id = f->id;
    c.len = f->len;
    memcpy(c.data, f->data, sizeof c.data);
    return c;
}

static void send_frame(daemon_t *d, loop_state_t *ls, const app_frame_t *f)
{
    const struct can_frame c = socketcan_frame(f);
    if (!can_socket_send(&d->can, &c)) {
        ls->pending |= FAULT_TX_ERROR;
        ls->tx_errors++;
        /* The interface is down: the kernel hands its pending ENETDOWN to whichever call comes
         * first, and a send that gets it leaves none for the receive to report. */
        if (errno == ENETDOWN) {
            ls->pending |= FAULT_BUS_ERROR;
        }
    }
}

/** One control cycle at daemon time now_ns, with the bits the loop found. */
static void run_cycle(daemon_t *d, loop_state_t *ls, int64_t now_ns, uint16_t found)
{
    const int64_t start_ns = daemon_clock_ns(CLOCK_MONOTONIC);
    const daemon_cycle_telemetry_traj_before_t traj_before =
        cycle_telemetry_traj_before(&d->traj, ls->last_faults);
    traj_input_poll(&d->traj, now_ns);
    uint16_t loop_faults = (uint16_t)(found | ls->pending | traj_input_faults(&d->traj, now_ns));
    if (ls->bus_degraded) {
        loop_faults |= FAULT_BUS_ERROR;
    }
    ls->pending = 0;
    app_cycle_output_t out;
    app_cycle_run(&d->cycle, now_ns, traj_input_view(&d->traj, now_ns), loop_faults, &out);
    send_frame(d, ls, &out.steering);
    send_frame(d, ls, &out.status);
    send_frame(d, ls, &out.engage_status);
    const int64_t sent_ns = daemon_clock_ns(CLOCK_MONOTONIC);
    cycle_stats_add(&d->compute_stats, sent_ns - start_ns);
    cycle_telemetry_publish(d, &out, ls->cycles, start_ns, sent_ns);
    cycle_telemetry_traj_events(d, &traj_before, out.faults, sent_ns);
    ls->last_faults = out.faults;
    ls->cycles++;
    const double t_s = (double)(now_ns - ls->first_tick_ns) * 1e-9;
    const float vx = d->cycle.inputs.seen[INPUT_STREAM_SPEED]
                         ? app_inputs_sample(&d->cycle.inputs)->vx_m_s : NAN;
    const daemon_trace_engage_t eng = {(unsigned)out.reason, out.blend, out.envelope_clamp,
                                       out.sent_angle_rad, out.actuator_residual_rad};
    trace_row(&d->trace, t_s, (unsigned)out.state, out.faults, out.core_ran ? &out.result : NULL,
              vx, &eng);
    log_change(d, ls, &out, now_ns);
    trace_flush(&d->trace, TRACE_FLUSH_ROWS);
}

/** Reload the gain table into the spare image; swap only when it loaded. */
static void reload_table(daemon_t *d)
{
    const unsigned spare = d->table_active ^ 1u;
    char err[512];
    if (table_load(d->cfg->table_path, &d->vf, &d->tables[spare], err, sizeof err) !=
        TABLE_LOAD_OK) {
        (void)fprintf(d->log,
                      "latctld: SIGHUP: table reload failed, keeping the table in use: %s\n", err);
        return;
    }
    app_cycle_set_table(&d->cycle, &d->tables[spare].table);
    table_image_release(&d->tables[d->table_active]);
    d->table_active = spare;
    (void)fprintf(d->log, "latctld: SIGHUP: table '%s' reloaded (%s, %u rows)\n",
                  d->cfg->table_path, d->tables[spare].origin,
                  (unsigned)d->tables[spare].table.n_rows);
}

static void handle_signals(daemon_t *d, loop_state_t *ls)
{
    struct signalfd_siginfo si;
    while (read(d->signal_fd, &si, sizeof si) == (ssize_t)sizeof si) {
        if (si.ssi_signo == SIGHUP) {
            reload_table(d);
        } else {
            ls->stop = true;
        }
    }
}

/** Move a kernel CLOCK_REALTIME receive stamp onto the daemon clock. */
static int64_t frame_time(const daemon_t *d, const loop_state_t *ls, const daemon_can_rx_t *rx)
{
    if (d->cfg->trigger == TRIGGER_FRAME) {
        return (int64_t)ls->samples * d->cycle_ns;
    }
    return rx->rx_realtime_ns != 0 ? rx->rx_realtime_ns + ls->rt_to_mono_ns
                                   : daemon_clock_ns(CLOCK_MONOTONIC);
}

/** Read every queued frame. Returns false on a fatal socket error. */
static bool drain_can(daemon_t *d, loop_state_t *ls)
{
    for (;;) {
        daemon_can_rx_t rx;
        switch (can_socket_recv(&d->can, &rx)) {
        case CAN_RX_NONE:
            return true;
        case CAN_RX_FRAME: {
            const int64_t t = frame_time(d, ls, &rx);
            const bool closes = app_frame_rx_handle(&d->cycle.rx, &d->cycle.inputs, rx.frame.can_id,
                                                    rx.frame.data, rx.frame.len, t);
            if (closes && d->cfg->trigger == TRIGGER_FRAME) {
                run_cycle(d, ls, t, 0);
                ls->samples++;
            }
            break;
        }
        case CAN_RX_ERROR:
            switch (can_error_frame_event(&rx.frame)) {
            case CAN_BUS_DEGRADED:
                ls->bus_degraded = true;
                break;
            case CAN_BUS_RECOVERED:
                ls->bus_degraded = false;
                break;
            case CAN_BUS_NO_CHANGE:
                break;
            }
            break;
        case CAN_RX_FAILED:
            if (errno == ENETDOWN || errno == EPROTO || errno == ENOBUFS) {
                ls->pending |= FAULT_BUS_ERROR; /* interface went down or odd frame: a fault */
                return true;
            }
            (void)fprintf(d->log, "latctld: CAN receive on '%s': %s\n", d->can.iface,
                          strerror(errno));
            return false;
        }
    }
}

/** Timer tick: how many expirations; >1 means cycles were missed. */
static void on_timer(daemon_t *d, loop_state_t *ls)
{
    uint64_t expirations = 0;
    if (read(d->timer_fd, &expirations, sizeof expirations) != (ssize_t)sizeof expirations) {
        return; /* EAGAIN: spurious wake-up */
    }
    ls->ticks += expirations;
    const int64_t tick_ns = ls->first_tick_ns + (int64_t)(ls->ticks - 1u) * d->cycle_ns;
    cycle_stats_add(&d->wake_stats, daemon_clock_ns(CLOCK_MONOTONIC) - tick_ns);
    run_cycle(d, ls, tick_ns, expirations > 1u ? FAULT_CYCLE_OVERRUN : 0);
}

int loop_run(daemon_t *d)
{
    loop_state_t ls;
    memset(&ls, 0, sizeof ls);
    ls.last_state = CAN_STATE_INIT;
    ls.last_reason = CAN_REASON_INIT;
    ls.log_tokens = LOG_TOKENS_MAX;
    int status = 0;
    if (d->cfg->trigger == TRIGGER_TIMER && !arm_timer(d, &ls)) {
        (void)fprintf(d->log, "latctld: timerfd_settime: %s\n", strerror(errno));
        status = EXIT_SYSTEM;
        ls.stop = true;
    }
    if (d->cfg->trigger == TRIGGER_FRAME) {
        ls.first_tick_ns = 0;
    }
    ls.log_refill_ns = clock_now(d, &ls);
    while (!ls.stop) {
        struct epoll_event ev[4];
        const int n = epoll_wait(d->epoll_fd, ev, 4, -1);
        if (n < 0) {
            if (errno == EINTR) {
                continue;
            }
            (void)fprintf(d->log, "latctld: epoll_wait: %s\n", strerror(errno));
            status = EXIT_SYSTEM;
            break;
        }
        ls.rt_to_mono_ns = daemon_clock_ns(CLOCK_MONOTONIC) - daemon_clock_ns(CLOCK_REALTIME);
        bool timer = false;
        for (int i = 0; i < n; i++) {
            if (ev[i].data.u64 == EV_SIGNAL) {
                handle_signals(d, &ls);
            } else if (ev[i].data.u64 == EV_TIMER) {
                timer = true;
            }
        }
        /* frames first, whatever epoll's order, so a tick sees every frame already received */
        if (!drain_can(d, &ls)) {
            status = EXIT_SYSTEM;
            break;
        }
        if (timer) {
            on_timer(d, &ls);
        }
    }
    app_frame_t final;
    app_output_build_final(&d->cycle.out, &final);
    const struct can_frame final_c = socketcan_frame(&final);
    if (!can_socket_send(&d->can, &final_c)) {
        (void)fprintf(d->log, "latctld: final ACTIVE=0 STEERING_CMD not sent: %s\n",
                      strerror(errno));
    }
    (void)fprintf(d->log,
                  "latctld: stopped after %u cycles: %u frames used, %u rejected, %u unpaired pose "
                  "halves, %u rx queue drops, %u tx errors\n",
                  (unsigned)ls.cycles, (unsigned)d->cycle.rx.frames_ok,
                  (unsigned)d->cycle.rx.frames_rejected, (unsigned)d->cycle.inputs.unpaired_halves,
                  (unsigned)d->can.rx_dropped, (unsigned)ls.tx_errors);
    cycle_stats_print(&d->wake_stats, "wake latency", d->log);
    cycle_stats_print(&d->compute_stats, "cycle compute (shm poll to frames sent)", d->log);
    return status;
}
