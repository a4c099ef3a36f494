/*
 * daemon_config.h — everything latctld is told at start, as parsed from its command line.
 *
 * Plain data, filled by cli_parse (cli.h); strings point into argv (or are static defaults) and
 * live as long as the process.
 */
#ifndef DAEMON_CONFIG_H
#define DAEMON_CONFIG_H

#include <stdbool.h>
#include <stdint.h>

typedef enum {
    TRIGGER_TIMER = 0, /**< a timerfd runs the cycle at rate_hz; ages in CLOCK_MONOTONIC */
    TRIGGER_FRAME = 1, /**< POSE_HEADING closes a sample and runs the cycle; ages in samples */
} daemon_trigger_t;

typedef struct {
    const char *can_iface;     /**< SocketCAN interface, e.g. "vcan0", "can0" */
    const char *vehicle_path;  /**< vehicle file (TOML subset, firmware/config/vehicle_file.h) */
    const char *table_path;    /**< gain table file (later also a flash device, "builtin") */
    char traj_name[256];       /**< POSIX shm name, always with its leading '/' */
    uint32_t rate_hz;          /**< cycle rate, 1..1000 */
    daemon_trigger_t trigger;
    const char *trace_path;    /**< per-cycle CSV, or NULL */
    const char *lcm_url;       /**< LCM provider for per-cycle telemetry, or NULL (off) */
    uint32_t traj_stale_ms;    /**< age after which the trajectory is stale; 0 = never */
    uint32_t engage_hold_ms;   /**< fault-free time before (re-)engaging */
    bool realtime;             /**< try SCHED_FIFO + mlockall */
    int rt_priority;           /**< SCHED_FIFO priority, 1..99 */
} daemon_config_t;

/** The cycle time in ns for cfg->rate_hz (rounded to the nearest ns). */
int64_t daemon_config_cycle_ns(const daemon_config_t *cfg);

#endif /* DAEMON_CONFIG_H */
