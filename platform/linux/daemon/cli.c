/* cli.c — latctld's command line (see cli.h). */
#include "cli.h"

#include <errno.h>
#include <getopt.h>
#include <net/if.h>
#include <stdlib.h>
#include <string.h>

#include "faults.h"

int64_t daemon_config_cycle_ns(const daemon_config_t *cfg)
{
    return (1000000000LL + cfg->rate_hz / 2u) / (int64_t)cfg->rate_hz;
}

static void print_usage(FILE *f)
{
    (void)fputs(
        "usage: latctld [--can IFACE] [--vehicle V.toml] [--table PATH] [--traj NAME]\n"
        "               [--rate HZ] [--trigger timer|frame] [--trace FILE.csv] [--lcm URL]\n"
        "               [--traj-stale-ms MS] [--engage-hold-ms MS] [--no-rt] [--rt-priority N]\n"
        "               [--help] [--version]\n",
        f);
}

static void print_help(FILE *f)
{
    print_usage(f);
    (void)fputs(
        "\n"
        "latctld: LQR lateral controller daemon. Reads VEHICLE_SPEED, YAW_RATE, POSE_XY and\n"
        "POSE_HEADING from SocketCAN, the trajectory from POSIX shared memory, runs one control\n"
        "cycle per period and sends STEERING_CMD and LATCTL_STATUS (dbc/latctl.dbc).\n"
        "\n"
        "options:\n"
        "  --can IFACE          SocketCAN interface (default vcan0)\n"
        "  --vehicle V.toml     vehicle file (default tables/sedan.toml)\n"
        "  --table PATH         gain table (default tables/sedan.bin): a table file, a flash\n"
        "                       device or image with A/B slots (/dev/mtdN: the newest valid\n"
        "                       slot), or 'builtin' (the table linked into latctld); it must\n"
        "                       have been solved for the vehicle file's parameters and Q/R\n"
        "  --traj NAME          trajectory shm object (default /latctl_traj)\n"
        "  --rate HZ            control rate, 1..1000 (default 100)\n"
        "  --trigger MODE       timer: a timer runs each cycle (default);\n"
        "                       frame: each POSE_HEADING frame runs a cycle and ages count\n"
        "                       closed samples at the nominal cycle time (lock-step simulation)\n"
        "  --trace FILE.csv     write one CSV row per cycle: time_s,state,faults,delta,...,vx\n"
        "  --lcm URL            publish telemetry on LCM (channels LATCTL_CYCLE, LATCTL_TRAJ)\n"
        "                       from a thread of its own, never delaying the cycle; e.g.\n"
        "                       udpm://239.255.76.67:7667?ttl=0 or file:///tmp/run.lcmlog?mode=w\n"
        "  --traj-stale-ms MS   trajectory older than this is a fault (default 1000, 0 = never)\n"
        "  --engage-hold-ms MS  fault-free time before engaging again (default 500)\n"
        "  --no-rt              do not try SCHED_FIFO and mlockall\n"
        "  --rt-priority N      SCHED_FIFO priority 1..99 (default 50)\n"
        "  --help, --version\n"
        "\n"
        "examples:\n"
        "  latctld --can vcan0 --vehicle tables/sedan.toml --table tables/sedan.bin\n"
        "  latctld --can can0 --traj /planner_path --rate 50 --vehicle v.toml --table v.bin\n"
        "  latctld --trigger frame --trace run.csv        # lock-step with a simulator\n"
        "  latctld --lcm 'udpm://239.255.76.67:7667?ttl=0' # live view with lcm-spy\n"
        "\n"
        "exit status: 0 stopped by SIGINT/SIGTERM (after a final ACTIVE=0 STEERING_CMD),\n"
        "  1 usage error, 2 bad vehicle file or gain table, 3 CAN interface or system error.\n",
        f);
}

static daemon_cli_result_t usage_error(FILE *err, const char *fmt, const char *arg)
{
    (void)fputs("latctld: ", err);
    (void)fprintf(err, fmt, arg);
    (void)fputc('\n', err);
    print_usage(err);
    return CLI_USAGE;
}

/** A decimal integer in [lo, hi], the whole string. */
static bool parse_uint(const char *s, unsigned long lo, unsigned long hi, uint32_t *out)
{
    if (s[0] < '0' || s[0] > '9') {
        return false;
    }
    char *end = NULL;
    errno = 0;
    const unsigned long v = strtoul(s, &end, 10);
    if (errno != 0 || *end != '\0' || v < lo || v > hi) {
        return false;
    }
    *out = (uint32_t)v;
    return true;
}

/** "NAME" or "/NAME" (one path component, as shm_open wants it) into "/NAME". */
static bool set_traj_name(daemon_config_t *cfg, const char *name)
{
    const char *base = name[0] == '/' ? name + 1 : name;
    if (base[0] == '\0' || strchr(base, '/') != NULL) {
        return false;
    }
    const int n = snprintf(cfg->traj_name, sizeof cfg->traj_name, "/%s", base);
    return n > 0 && (size_t)n < sizeof cfg->traj_name;
}

enum { OPT_TRAJ_STALE = 256, OPT_ENGAGE_HOLD, OPT_NO_RT, OPT_RT_PRIORITY, OPT_LCM };

daemon_cli_result_t cli_parse(int argc, char **argv, daemon_config_t *cfg, FILE *out, FILE *err)
{
    static const struct option longopts[] = {
        {"can", required_argument, NULL, 'c'},
        {"vehicle", required_argument, NULL, 'v'},
        {"table", required_argument, NULL, 't'},
        {"traj", required_argument, NULL, 'j'},
        {"rate", required_argument, NULL, 'r'},
        {"trigger", required_argument, NULL, 'g'},
        {"trace", required_argument, NULL, 'o'},
        {"traj-stale-ms", required_argument, NULL, OPT_TRAJ_STALE},
        {"lcm", required_argument, NULL, OPT_LCM},
        {"engage-hold-ms", required_argument, NULL, OPT_ENGAGE_HOLD},
        {"no-rt", no_argument, NULL, OPT_NO_RT},
        {"rt-priority", required_argument, NULL, OPT_RT_PRIORITY},
        {"help", no_argument, NULL, 'h'},
        {"version", no_argument, NULL, 'V'},
        {NULL, 0, NULL, 0},
    };
    *cfg = (daemon_config_t){
        .can_iface = "vcan0",
        .vehicle_path = "tables/sedan.toml",
        .table_path = "tables/sedan.bin",
        .traj_name = "/latctl_traj",
        .rate_hz = 100,
        .trigger = TRIGGER_TIMER,
        .trace_path = NULL,
        .lcm_url = NULL,
        .traj_stale_ms = 1000,
        .engage_hold_ms = (uint32_t)(FAULTS_DEFAULT_HOLD_NS / 1000000),
        .realtime = true,
        .rt_priority = 50,
    };
    optind = 1;
    opterr = 0; /* our own one-line messages */
    for (;;) {
        const int prev = optind;
        const int opt = getopt_long(argc, argv, ":h", longopts, NULL);
        if (opt == -1) {
            break;
        }
        uint32_t u = 0;
        switch (opt) {
        case 'c':
            if (optarg[0] == '\0' || strlen(optarg) >= IFNAMSIZ) {
                return usage_error(err, "--can: bad interface name '%s'", optarg);
            }
            cfg->can_iface = optarg;
            break;
        case 'v':
            cfg->vehicle_path = optarg;
            break;
        case 't':
            cfg->table_path = optarg;
            break;
        case 'j':
            if (!set_traj_name(cfg, optarg)) {
                return usage_error(err, "--traj: bad shm name '%s' (one name, no '/' inside)",
                                   optarg);
            }
            break;
        case 'r':
            if (!parse_uint(optarg, 1, 1000, &cfg->rate_hz)) {
                return usage_error(err, "--rate: '%s' is not an integer 1..1000 Hz", optarg);
            }
            break;
        case 'g':
            if (strcmp(optarg, "timer") == 0) {
                cfg->trigger = TRIGGER_TIMER;
            } else if (strcmp(optarg, "frame") == 0) {
                cfg->trigger = TRIGGER_FRAME;
            } else {
                return usage_error(err, "--trigger: '%s' is neither timer nor frame", optarg);
            }
            break;
        case 'o':
            cfg->trace_path = optarg;
            break;
        case OPT_LCM:
            if (optarg[0] == '\0') {
                return usage_error(err, "--lcm: empty provider URL%s", "");
            }
            cfg->lcm_url = optarg;
            break;
        case OPT_TRAJ_STALE:
            if (!parse_uint(optarg, 0, 3600000, &cfg->traj_stale_ms)) {
                return usage_error(err, "--traj-stale-ms: '%s' is not 0..3600000", optarg);
            }
            break;
        case OPT_ENGAGE_HOLD:
            if (!parse_uint(optarg, 0, 60000, &cfg->engage_hold_ms)) {
                return usage_error(err, "--engage-hold-ms: '%s' is not 0..60000", optarg);
            }
            break;
        case OPT_NO_RT:
            cfg->realtime = false;
            break;
        case OPT_RT_PRIORITY:
            if (!parse_uint(optarg, 1, 99, &u)) {
                return usage_error(err, "--rt-priority: '%s' is not 1..99", optarg);
            }
            cfg->rt_priority = (int)u;
            break;
        case 'h':
            print_help(out);
            return CLI_DONE;
        case 'V':
            (void)fprintf(out, "latctld %s\n", LATCTLD_VERSION);
            return CLI_DONE;
        case ':':
            return usage_error(err, "option '%s' needs an argument", argv[prev]);
        default:
            return usage_error(err, "unknown option '%s'", argv[prev]);
        }
    }
    if (optind < argc) {
        return usage_error(err, "unexpected argument '%s'", argv[optind]);
    }
    return CLI_RUN;
}
