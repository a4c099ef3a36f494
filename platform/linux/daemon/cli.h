/*
 * cli.h — latctld's command line: getopt_long into a daemon_config_t, usage, --help, --version.
 *
 * Exit codes of latctld (documented in --help and README.md):
 *   0 clean stop (SIGINT/SIGTERM), --help, --version
 *   1 usage: unknown option, missing or malformed argument
 *   2 configuration: vehicle file, gain table (missing, corrupt, for another vehicle/QR), rate
 *   3 system: CAN interface (missing, not CAN, down), sockets, timers, shm, trace file
 */
#ifndef DAEMON_CLI_H
#define DAEMON_CLI_H

#include <stdio.h>

#include "daemon_config.h"

enum { EXIT_USAGE = 1, EXIT_CONFIG = 2, EXIT_SYSTEM = 3 };

#define LATCTLD_VERSION "0.1.0"

typedef enum {
    CLI_RUN = 0,   /**< cfg is filled: start the daemon */
    CLI_DONE = 1,  /**< --help or --version was printed on `out`: exit 0 */
    CLI_USAGE = 2, /**< one error line and the usage were printed on `err`: exit EXIT_USAGE */
} daemon_cli_result_t;

/**
 * Parse argv. Defaults: --can vcan0, --vehicle tables/sedan.toml, --table tables/sedan.bin,
 * --traj /latctl_traj, --rate 100, --trigger timer, no trace, --traj-stale-ms 1000,
 * --engage-hold-ms 500, realtime on with priority 50. Uses getopt_long (resets optind).
 */
daemon_cli_result_t cli_parse(int argc, char **argv, daemon_config_t *cfg, FILE *out, FILE *err);

#endif /* DAEMON_CLI_H */
