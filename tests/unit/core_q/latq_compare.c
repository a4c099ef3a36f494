/*
 * latq-compare — the float core and the fixed-point core side by side over state CSV rows (the
 * driver of tests/python/test_fixed_vs_float.py).
 *
 *   latq-compare --vehicle V.toml --table T.bin --traj PATH.csv [--independent] [--dt S]
 *       < states.csv > out.csv
 *
 * stdin: latctl-step's state CSV (x,y,phi,vx,vy,yaw_rate). stdout, one row per state: the
 * float core's columns (delta,delta_ff,e_d,e_d_dot,e_phi,e_phi_dot,k_r,k1..k4,index,flags,
 * delta_unlimited),
 * the same from the fixed core with a q_ prefix (Q values divided by their scale, %.12g), and
 * saturations. Each core keeps its own context across rows (--independent: reset before each).
 * Exit status 0 ok, 1 bad use, 2 bad input.
 */
#include <getopt.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "lat_cycle.h"
#include "latq_cycle.h"
#include "latq_traj.h"
#include "latq_vehicle.h"
#include "state_csv.h"
#include "table_source.h"
#include "traj_csv.h"
#include "vehicle_file.h"

#define COLUMNS \
    "delta,delta_ff,e_d,e_d_dot,e_phi,e_phi_dot,k_r,k1,k2,k3,k4,index,flags,delta_unlimited"

static const char USAGE[] =
    "usage: latq-compare --vehicle V.toml --table T.bin --traj PATH.csv [--independent]\n"
    "                    [--dt S] < states.csv\n"
    "example:\n"
    "  latq-compare --vehicle tables/sedan.toml --table tables/sedan.bin --traj p.csv < s.csv\n";

static int fail(const char *why)
{
    fprintf(stderr, "latq-compare: %s\n", why);
    return 2;
}

static double q(int32_t v, unsigned frac) { return (double)v / (double)(1ull << frac); }

static void print_rows(const lat_result_t *f, const latq_result_t *r)
{
    printf("%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%u,%u,%.9g,",
           (double)f->delta_rad, (double)f->delta_ff_rad, (double)f->e[0], (double)f->e[1], (double)f->e[2],
           (double)f->e[3], (double)f->k_r_1_m, (double)f->k[0], (double)f->k[1],
           (double)f->k[2], (double)f->k[3], f->match_index, f->flags,
           (double)f->delta_unlimited_rad);
    printf("%.12g,%.12g,%.12g,%.12g,%.12g,%.12g,%.12g,%.12g,%.12g,%.12g,%.12g,%u,%u,%.12g,%u\n",
           q(r->delta_q24, LATQ_DELTA_FRAC), q(r->delta_ff_q24, LATQ_DELTA_FRAC),
           q(r->e_d_q16, LATQ_POS_FRAC), q(r->e_d_dot_q20, LATQ_SPEED_FRAC),
           q(r->e_phi_q29, LATQ_RAD_FRAC), q(r->e_phi_dot_q24, LATQ_RATE_FRAC),
           q(r->k_r_q28, LATQ_KAPPA_FRAC), q(r->k_q24[0], LATQ_GAIN_FRAC),
           q(r->k_q24[1], LATQ_GAIN_FRAC), q(r->k_q24[2], LATQ_GAIN_FRAC),
           q(r->k_q24[3], LATQ_GAIN_FRAC), r->match_index, r->flags,
           q(r->delta_unlimited_q24, LATQ_DELTA_FRAC), r->saturations);
}

typedef struct {
    const lat_vehicle_t *veh;
    const lat_table_t *table;
    const lat_traj_t *traj;
    latq_vehicle_t qveh;
    latq_table_t qtable;
    latq_traj_t qtraj;
    float dt_s;
    bool independent;
} cores_t;

static int run_rows(const cores_t *c)
{
    char line[1024], why[160];
    if (fgets(line, sizeof line, stdin) == NULL || !state_csv_is_header(line)) {
        return fail("stdin:1: header must be " STATE_CSV_HEADER);
    }
    puts(COLUMNS ",q_" "delta,q_delta_ff,q_e_d,q_e_d_dot,q_e_phi,q_e_phi_dot,q_k_r,q_k1,q_k2,"
         "q_k3,q_k4,q_index,q_flags,q_delta_unlimited,saturations");
    lat_ctx_t fctx;
    latq_ctx_t qctx;
    lat_cycle_reset(&fctx);
    latq_cycle_reset(&qctx);
    for (unsigned long n = 2; fgets(line, sizeof line, stdin) != NULL; n++) {
        lat_state_t st;
        if (!state_csv_parse(line, &st, why, sizeof why)) {
            fprintf(stderr, "latq-compare: stdin:%lu: %s\n", n, why);
            return 2;
        }
        if (c->independent) {
            lat_cycle_reset(&fctx);
            latq_cycle_reset(&qctx);
        }
        lat_result_t f;
        latq_result_t r;
        (void)lat_cycle_run(&fctx, c->veh, c->table, c->traj, &st, c->dt_s, &f);
        (void)latq_cycle_run(&qctx, &c->qveh, &c->qtable, &c->qtraj, &st, c->dt_s, &r);
        print_rows(&f, &r);
    }
    return fflush(stdout) == 0 && !ferror(stdout) && !ferror(stdin) ? 0 : fail("I/O error");
}

/* Convert what the float core uses into the fixed core's structs, as a firmware would at
 * start-up (vehicle, table) and on accepting a trajectory; then run every row. */
static int convert_and_run(cores_t *c)
{
    latq_gain_row_t *rows = calloc(c->table->n_rows, sizeof *rows);
    latq_traj_point_t *pts = calloc(c->traj->count, sizeof *pts);
    int rc;
    uint32_t bad = 0;
    if (rows == NULL || pts == NULL) {
        rc = fail("out of memory");
    } else if (!latq_vehicle_init(c->veh, &c->qveh)) {
        rc = fail("vehicle does not fit the Q formats");
    } else if (!latq_table_init(c->table, rows, c->table->n_rows, &c->qtable)) {
        rc = fail("table does not fit the Q formats");
    } else if (latq_traj_init(c->traj, pts, c->traj->count, &c->qtraj, &bad) != LATQ_TRAJ_OK) {
        fprintf(stderr, "latq-compare: trajectory point %u does not fit the Q formats\n", bad);
        rc = 2;
    } else {
        rc = run_rows(c);
    }
    free(rows);
    free(pts);
    return rc;
}

int main(int argc, char **argv)
{
    static const struct option longs[] = {
        {"vehicle", required_argument, NULL, 'v'}, {"table", required_argument, NULL, 't'},
        {"traj", required_argument, NULL, 'p'},    {"dt", required_argument, NULL, 'd'},
        {"independent", no_argument, NULL, 'i'},
        {NULL, 0, NULL, 0},
    };
    const char *veh_path = NULL, *table_spec = NULL, *traj_path = NULL;
    float dt_s = 0.01f;
    bool independent = false;
    for (int o; (o = getopt_long(argc, argv, "", longs, NULL)) != -1;) {
        switch (o) {
        case 'v': veh_path = optarg; break;
        case 't': table_spec = optarg; break;
        case 'p': traj_path = optarg; break;
        case 'd': dt_s = strtof(optarg, NULL); break;
        case 'i': independent = true; break;
        default: fputs(USAGE, stderr); return 1;
        }
    }
    if (veh_path == NULL || table_spec == NULL || traj_path == NULL || optind != argc ||
        !(dt_s > 0.0f)) {
        fputs(USAGE, stderr);
        return 1;
    }
    char err[256];
    vehicle_file_t vf;
    table_source_t src;
    traj_csv_t traj;
    if (!vehicle_file_load(veh_path, &vf, err, sizeof err)) {
        return fail(err);
    }
    if (!table_source_load(table_spec, &src, err, sizeof err)) {
        return fail(err);
    }
    if (!traj_csv_load(traj_path, 1u, &traj, err, sizeof err)) {
        table_source_release(&src);
        return fail(err);
    }
    cores_t c = { .veh = &vf.vehicle, .table = &src.table, .traj = &traj.view, .dt_s = dt_s,
                  .independent = independent };
    const int rc = convert_and_run(&c);
    traj_csv_free(&traj);
    table_source_release(&src);
    return rc;
}
