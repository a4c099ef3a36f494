/*
 * daemon.h — everything one running latctld owns, set up by main.c and driven by loop.c.
 */
#ifndef DAEMON_H
#define DAEMON_H

#include <stdint.h>
#include <stdio.h>

#include "can_socket.h"
#include "cycle.h"
#include "cycle_stats.h"
#include "daemon_config.h"
#include "table_load.h"
#include "telemetry.h"
#include "trace.h"
#include "traj_input.h"
#include "vehicle_file.h"

typedef struct {
    const daemon_config_t *cfg;
    vehicle_file_t vf;
    FILE *log;
    daemon_table_image_t tables[2]; /**< [table_active] in use; the other takes a SIGHUP reload */
    unsigned table_active;
    daemon_can_socket_t can;
    daemon_traj_input_t traj;
    daemon_trace_t trace;
    telemetry_t *telemetry;  /**< --lcm publisher, NULL when off */
    app_cycle_t cycle;
    daemon_cycle_stats_t wake_stats;    /**< timer mode: tick → wake-up */
    daemon_cycle_stats_t compute_stats; /**< cycle start (shm poll) → both frames sent */
    int64_t cycle_ns;
    int epoll_fd, timer_fd, signal_fd; /**< loop.c's descriptors, -1 when closed */
} daemon_t;

#endif /* DAEMON_H */
