/*
 * latctl-step — run the controller core over CSV rows as consecutive control cycles, to replay
 * and debug it offline.
 *
 *   latctl-step --vehicle V.toml --table T.bin --traj PATH.csv [--independent] [--dt S]
 *       < states.csv > out.csv
 *
 * stdin: header x,y,phi,vx,vy,yaw_rate, one state per line (map frame, metres, rad, m/s, rad/s).
 * stdout: header delta,delta_ff,e_d,e_d_dot,e_phi,e_phi_dot,k_r,k1,k2,k3,k4,index,flags, one
 * lat_cycle_run result per input row (%.9g floats; flags as the decimal bitmask of lat_types.h).
 * The table (a file, a flash slot image, or "builtin") must have been solved for the vehicle
 * file. Exit status: 0 ok, 1 bad use, 2 bad input (one line on stderr naming file and line).
 */
#include <errno.h>
#include <getopt.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "lat_cycle.h"
#include "state_csv.h"
#include "table_source.h"
#include "traj_csv.h"
#include "vehicle_file.h"
#include "vehicle_file_load.h"

enum { EXIT_USAGE = 1, EXIT_INPUT = 2, MAX_LINE = 1024 };

static const char USAGE[] =
    "usage: latctl-step --vehicle V.toml --table T.bin --traj PATH.csv [--independent] [--dt S]\n"
    "                   < states.csv > out.csv\n"
    "  --vehicle FILE  vehicle file (tables/README.md)\n"
    "  --table SPEC    gain table file, flash slot image, or \"builtin\"; must match the vehicle\n"
    "  --traj FILE     trajectory CSV x,y,theta,kappa (map frame)\n"
    "  --independent   every row is a fresh start (no window, rate limit from 0)\n"
    "  --dt S          time between rows, s (default 0.01)\n"
    "stdin columns x,y,phi,vx,vy,yaw_rate; stdout columns\n"
    "delta,delta_ff,e_d,e_d_dot,e_phi,e_phi_dot,k_r,k1,k2,k3,k4,index,flags\n"
    "example:\n"
    "  latctl-step --vehicle tables/sedan.toml --table tables/sedan.bin --traj path.csv \\\n"
    "      < states.csv > out.csv\n";

typedef struct {
    const char *vehicle, *table, *traj;
    bool independent;
    float dt_s;
} options_t;

static int usage(const char *why)
{
    fprintf(stderr, "latctl-step: %s\n%s", why, USAGE);
    return EXIT_USAGE;
}

static int input_error(const char *why)
{
    fprintf(stderr, "latctl-step: %s\n", why);
    return EXIT_INPUT;
}

/* 0 when parsed, -1 when --help was printed, else the exit status to return. */
static int parse_options(int argc, char **argv, options_t *o)
{
    static const struct option longs[] = {
        {"vehicle", required_argument, NULL, 'v'}, {"table", required_argument, NULL, 't'},
        {"traj", required_argument, NULL, 'p'},    {"independent", no_argument, NULL, 'i'},
        {"dt", required_argument, NULL, 'd'},      {"help", no_argument, NULL, 'h'},
        {NULL, 0, NULL, 0},
    };
    *o = (options_t){.dt_s = 0.01f};
    int c;
    opterr = 0;
    while ((c = getopt_long(argc, argv, "", longs, NULL)) != -1) {
        switch (c) {
        case 'v': o->vehicle = optarg; break;
        case 't': o->table = optarg; break;
        case 'p': o->traj = optarg; break;
        case 'i': o->independent = true; break;
        case 'd': {
            char *end;
            errno = 0;
            const double dt = strtod(optarg, &end);
            if (end == optarg || *end != '\0' || errno != 0 || !(dt > 0.0) || dt > 1.0) {
                return usage("--dt wants a time in (0, 1] s");
            }
            o->dt_s = (float)dt;
            break;
        }
        case 'h': fputs(USAGE, stdout); return -1;
        default: return usage("unknown option or missing argument");
        }
    }
    if (optind != argc) {
        return usage("unexpected argument (states come on stdin)");
    }
    if (o->vehicle == NULL || o->table == NULL || o->traj == NULL) {
        return usage("--vehicle, --table and --traj are required");
    }
    return 0;
}

static void print_result(const lat_result_t *r)
{
    printf("%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%u,%u\n", (double)r->delta_rad,
           (double)r->delta_ff_rad, (double)r->e[LAT_E_D], (double)r->e[LAT_E_D_DOT],
           (double)r->e[LAT_E_PHI], (double)r->e[LAT_E_PHI_DOT], (double)r->k_r_1_m,
           (double)r->k[0], (double)r->k[1], (double)r->k[2], (double)r->k[3], r->match_index,
           r->flags);
}

/* Every state row on stdin through lat_cycle_run. */
static int run_rows(const options_t *o, const lat_vehicle_t *veh, const lat_table_t *table,
                    const lat_traj_t *traj)
{
    char line[MAX_LINE];
    char why[160];
    if (fgets(line, sizeof line, stdin) == NULL || !state_csv_is_header(line)) {
        return input_error("stdin:1: header must be " STATE_CSV_HEADER);
    }
    puts("delta,delta_ff,e_d,e_d_dot,e_phi,e_phi_dot,k_r,k1,k2,k3,k4,index,flags");
    lat_ctx_t ctx;
    lat_cycle_reset(&ctx);
    for (unsigned long line_no = 2; fgets(line, sizeof line, stdin) != NULL; line_no++) {
        if (strchr(line, '\n') == NULL && !feof(stdin)) {
            snprintf(why, sizeof why, "stdin:%lu: line longer than %d bytes", line_no, MAX_LINE);
            return input_error(why);
        }
        lat_state_t st;
        char reason[128];
        if (!state_csv_parse(line, &st, reason, sizeof reason)) {
            snprintf(why, sizeof why, "stdin:%lu: %s", line_no, reason);
            return input_error(why);
        }
        if (o->independent) {
            lat_cycle_reset(&ctx);
        }
        lat_result_t r;
        (void)lat_cycle_run(&ctx, veh, table, traj, &st, o->dt_s, &r);
        print_result(&r);
    }
    if (ferror(stdin)) {
        return input_error("stdin: read error");
    }
    if (fflush(stdout) != 0 || ferror(stdout)) {
        return input_error("stdout: write error");
    }
    return 0;
}

int main(int argc, char **argv)
{
    options_t o;
    const int bad = parse_options(argc, argv, &o);
    if (bad != 0) {
        return bad < 0 ? 0 : bad;
    }
    char err[256];
    vehicle_file_t vf;
    if (!vehicle_file_load(o.vehicle, &vf, err, sizeof err)) {
        return input_error(err);
    }
    table_source_t src;
    if (!table_source_load(o.table, &src, err, sizeof err)) {
        return input_error(err);
    }
    char why[200];
    if (!vehicle_file_matches_table(&vf, &src.table, why, sizeof why)) {
        snprintf(err, sizeof err, "%s was not solved for %s: %s", o.table, o.vehicle, why);
        table_source_release(&src);
        return input_error(err);
    }
    traj_csv_t traj;
    if (!traj_csv_load(o.traj, 1u, &traj, err, sizeof err)) {
        table_source_release(&src);
        return input_error(err);
    }
    const int rc = run_rows(&o, &vf.vehicle, &src.table, &traj.view);
    traj_csv_free(&traj);
    table_source_release(&src);
    return rc;
}
