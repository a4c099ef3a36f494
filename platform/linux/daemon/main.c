/*
 * main.c — latctld: parse, load and check everything once, then hand over to the loop.
 *
 * Start-up order (each step's failure prints one line and exits with the code of cli.h):
 * command line (1) → vehicle file (2) → limits the CAN matrix can carry, DARE / dare-actuator
 * sample time vs --rate (2) → gain table: readable, valid, solved for this vehicle and Q/R (2) → CAN interface
 * (3) → LCM telemetry when --lcm (3) → trace file (3) → trajectory buffers (3) → the cycle: envelope and actuator monitor from the vehicle
 * file (2) → signals, timer, epoll (3) → SCHED_FIFO + mlockall
 * (a warning when not permitted) → loop. A missing trajectory is not a start-up error: it is
 * the NO_TRAJ fault, reported on the bus until the planner publishes.
 */
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include "daemon.h"
#include "latctl_limits.h"
#include "loop.h"
#include "rt.h"
#include "vehicle_file_load.h"

static int start_error(FILE *log, int code, const char *line)
{
    (void)fprintf(log, "latctld: %s\n", line);
    return code;
}

/** Checks between the vehicle file, the table and the command line. */
static bool config_consistent(const daemon_t *d, char *err, size_t err_len)
{
    const lat_vehicle_t *v = &d->vf.vehicle;
    /* the largest |STEER_ANGLE| a frame carries (latctl_limits.h, generated from the DBC) */
    const double dbc_max_steer_rad = LATCTL_STEERING_CMD_STEER_ANGLE_MAX;
    if ((double)v->max_steer_rad > dbc_max_steer_rad) {
        (void)snprintf(err, err_len,
                       "vehicle file '%s': max_steer %.4f rad exceeds STEER_ANGLE's DBC range "
                       "%.1f rad",
                       d->cfg->vehicle_path, (double)v->max_steer_rad, dbc_max_steer_rad);
        return false;
    }
    const double period_s = (double)d->cycle_ns * 1e-9;
    const double ts_s = (double)d->vf.ts_s;
    const bool discrete = d->vf.method == LAT_METHOD_DARE || d->vf.method == LAT_METHOD_DARE_ACTUATOR;
    if (discrete && fabs(ts_s - period_s) > 1e-6 * ts_s) {
        (void)snprintf(err, err_len,
                       "vehicle file '%s': %s gains are for ts = %g s but --rate %u Hz runs every "
                       "%g s",
                       d->cfg->vehicle_path,
                       d->vf.method == LAT_METHOD_DARE ? "DARE" : "dare-actuator", ts_s,
                       (unsigned)d->cfg->rate_hz, period_s);
        return false;
    }
    return true;
}

static int run(const daemon_config_t *cfg, daemon_t *d)
{
    char err[512];
    d->cfg = cfg;
    d->log = stderr;
    d->cycle_ns = daemon_config_cycle_ns(cfg);
    if (!vehicle_file_load(cfg->vehicle_path, &d->vf, err, sizeof err)) {
        return start_error(d->log, EXIT_CONFIG, err);
    }
    if (!config_consistent(d, err, sizeof err)) {
        return start_error(d->log, EXIT_CONFIG, err);
    }
    if (table_load(cfg->table_path, &d->vf, &d->tables[0], err, sizeof err) != TABLE_LOAD_OK) {
        return start_error(d->log, EXIT_CONFIG, err);
    }
    uint32_t ids[CAN_INPUT_KINDS];
    for (unsigned k = 0; k < CAN_INPUT_KINDS; k++) {
        ids[k] = can_input_frame_id((can_input_kind_t)k);
    }
    if (can_socket_open(&d->can, cfg->can_iface, ids, CAN_INPUT_KINDS, err, sizeof err) !=
        CAN_OPEN_OK) {
        return start_error(d->log, EXIT_SYSTEM, err);
    }
    if (cfg->lcm_url != NULL) {
        d->telemetry = telemetry_open(cfg->lcm_url, err, sizeof err);
        if (d->telemetry == NULL) {
            return start_error(d->log, EXIT_SYSTEM, err);
        }
    }
    if (!trace_open(&d->trace, cfg->trace_path)) {
        (void)snprintf(err, sizeof err, "trace '%s': %s", cfg->trace_path, strerror(errno));
        return start_error(d->log, EXIT_SYSTEM, err);
    }
    const int64_t stale_ns = (int64_t)cfg->traj_stale_ms * 1000000LL;
    if (!traj_input_init(&d->traj, cfg->traj_name, stale_ns, cfg->trigger == TRIGGER_TIMER,
                         d->log)) {
        return start_error(d->log, EXIT_SYSTEM, "trajectory buffers: out of memory");
    }
    if (!app_cycle_init(&d->cycle, &d->vf, &d->tables[0].table, d->cycle_ns,
                        (int64_t)cfg->engage_hold_ms * 1000000LL)) {
        (void)snprintf(err, sizeof err,
                       "vehicle file '%s': its figures make no safety envelope or actuator monitor",
                       cfg->vehicle_path);
        return start_error(d->log, EXIT_CONFIG, err);
    }
    if (!loop_setup(d)) {
        return EXIT_SYSTEM;
    }
    if (cfg->realtime) {
        (void)rt_setup(cfg->rt_priority, d->log);
    }
    (void)fprintf(d->log,
                  "latctld %s: %s, table '%s' (%s, %u rows), trajectory %s, %u Hz %s trigger\n",
                  LATCTLD_VERSION, cfg->can_iface, cfg->table_path, d->tables[0].origin,
                  (unsigned)d->tables[0].table.n_rows, cfg->traj_name, (unsigned)cfg->rate_hz,
                  cfg->trigger == TRIGGER_TIMER ? "timer" : "frame");
    return loop_run(d);
}

int main(int argc, char **argv)
{
    daemon_config_t cfg;
    switch (cli_parse(argc, argv, &cfg, stdout, stderr)) {
    case CLI_RUN:
        break;
    case CLI_DONE:
        return 0;
    case CLI_USAGE:
        return EXIT_USAGE;
    }
    static daemon_t d; /* large (trajectory bookkeeping, stats): not on the stack */
    memset(&d, 0, sizeof d);
    d.can.fd = d.epoll_fd = d.timer_fd = d.signal_fd = -1;
    d.traj.reader.fd = -1;
    const int status = run(&cfg, &d);
    if (!trace_close(&d.trace)) {
        (void)fprintf(stderr, "latctld: warning: trace '%s' incomplete\n", cfg.trace_path);
    }
    if (d.telemetry != NULL && telemetry_dropped(d.telemetry) != 0) {
        (void)fprintf(stderr, "latctld: telemetry: %llu records dropped (publisher behind)\n",
                      (unsigned long long)telemetry_dropped(d.telemetry));
    }
    telemetry_close(d.telemetry);
    loop_teardown(&d);
    traj_input_close(&d.traj);
    can_socket_close(&d.can);
    for (unsigned i = 0; i < 2; i++) {
        table_image_release(&d.tables[i]);
    }
    return status;
}
