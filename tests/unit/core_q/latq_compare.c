/*
 * latq-compare — the float core and the fixed-point core side by side over state CSV rows (the
 * driver of tests/python/test_fixed_vs_float.py).
 *
 *   latq-compare --vehicle V.toml --table T.bin --traj PATH.csv [--independent] [--dt S]
 *       < states.csv > out.csv
 *
 * stdin: latctl-step's state CSV (x,y,phi,vx,vy,yaw_rate), optionally with three more columns
 * blend,measured,hold (the caller's per-cycle inputs; see USAGE). stdout, one row per state:
 * the float core's columns (delta,delta_ff,e_d,e_d_dot,e_phi,e_phi_dot,k_r,k1..k4,index,flags,
 * delta_unlimited,preview_index,act_pred,act_delta,n_gains,k5..k21), the same from the fixed
 * core with a q_ prefix (Q values divided by their scale, %.12g), and saturations. It is also
 * the C side of tests/python/test_core_vs_reference.py's multi-cycle comparison. Each core
 * keeps its own context across rows (--independent: reset before each).
 * Exit status 0 ok, 1 bad use, 2 bad input.
 */
#include <getopt.h>
#include <math.h>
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
#include "vehicle_file_load.h"

#define BASE_COLUMNS \
    "delta,delta_ff,e_d,e_d_dot,e_phi,e_phi_dot,k_r,k1,k2,k3,k4,index,flags,delta_unlimited," \
    "preview_index,act_pred,act_delta,n_gains"
#define EXTRA_HEADER STATE_CSV_HEADER ",blend,measured,hold"

static const char USAGE[] =
    "usage: latq-compare --vehicle V.toml --table T.bin --traj PATH.csv [--independent]\n"
    "                    [--dt S] < states.csv\n"
    "stdin: x,y,phi,vx,vy,yaw_rate[,blend,measured,hold]: the optional columns are set before\n"
    "each cycle (blend α; a measured road-wheel angle, nan = none; hold: lat_cycle_hold at that\n"
    "angle first, nan = none). stdout per core: " BASE_COLUMNS ",k5..k21 (the fixed core's\n"
    "with a q_ prefix), then saturations.\n"
    "example:\n"
    "  latq-compare --vehicle tables/sedan.toml --table tables/sedan.bin --traj p.csv < s.csv\n";

static int fail(const char *why)
{
    fprintf(stderr, "latq-compare: %s\n", why);
    return 2;
}

static double q(int32_t v, unsigned frac) { return (double)v / (double)(1ull << frac); }

static void print_header(const char *prefix)
{
    char cols[] = BASE_COLUMNS;
    for (char *tok = strtok(cols, ","); tok != NULL; tok = strtok(NULL, ",")) {
        printf("%s%s,", prefix, tok);
    }
    for (unsigned i = LAT_N_STATES; i < LAT_MAX_GAINS; i++) {
        printf("%sk%u,", prefix, i + 1u);
    }
}

static void print_rows(const lat_result_t *f, const latq_result_t *r)
{
    printf("%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%u,%u,%.9g,%u,%.9g,%.9g,%u,",
           (double)f->delta_rad, (double)f->delta_ff_rad, (double)f->e[0], (double)f->e[1],
           (double)f->e[2], (double)f->e[3], (double)f->k_r_1_m, (double)f->k[0],
           (double)f->k[1], (double)f->k[2], (double)f->k[3], f->match_index, f->flags,
           (double)f->delta_unlimited_rad, f->preview_index, (double)f->act_pred_rad,
           (double)f->act_delta_rad, f->n_gains);
    for (unsigned i = LAT_N_STATES; i < LAT_MAX_GAINS; i++) {
        printf("%.9g,", (double)f->k[i]);
    }
    printf("%.12g,%.12g,%.12g,%.12g,%.12g,%.12g,%.12g,%.12g,%.12g,%.12g,%.12g,%u,%u,%.12g,%u,"
           "%.12g,%.12g,%u,",
           q(r->delta_q24, LATQ_DELTA_FRAC), q(r->delta_ff_q24, LATQ_DELTA_FRAC),
           q(r->e_d_q16, LATQ_POS_FRAC), q(r->e_d_dot_q20, LATQ_SPEED_FRAC),
           q(r->e_phi_q29, LATQ_RAD_FRAC), q(r->e_phi_dot_q24, LATQ_RATE_FRAC),
           q(r->k_r_q28, LATQ_KAPPA_FRAC), q(r->k_q24[0], LATQ_GAIN_FRAC),
           q(r->k_q24[1], LATQ_GAIN_FRAC), q(r->k_q24[2], LATQ_GAIN_FRAC),
           q(r->k_q24[3], LATQ_GAIN_FRAC), r->match_index, r->flags,
           q(r->delta_unlimited_q24, LATQ_DELTA_FRAC), r->preview_index,
           q(r->act_pred_q28, LATQ_ANGLE_FRAC), q(r->act_delta_q28, LATQ_ANGLE_FRAC), r->n_gains);
    for (unsigned i = LAT_N_STATES; i < LAT_MAX_GAINS; i++) {
        printf("%.12g,", q(r->k_q24[i], LATQ_GAIN_FRAC));
    }
    printf("%u\n", r->saturations);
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

/* The caller's per-cycle inputs of the extended format. */
typedef struct {
    double blend, measured, hold;
} extras_t;

/* Split "state,blend,measured,hold": parse the state part with state_csv_parse and the rest
 * with strtod; false with a reason otherwise. */
static bool parse_extended(const char *line, lat_state_t *st, extras_t *x, char *why, size_t n)
{
    const char *p = line;
    for (int commas = 0; commas < 6; p++) {
        if (*p == '\0') {
            snprintf(why, n, "expected 9 columns");
            return false;
        }
        commas += *p == ',';
    }
    char state_part[1024];
    const size_t len = (size_t)(p - 1 - line);
    if (len >= sizeof state_part) {
        snprintf(why, n, "line too long");
        return false;
    }
    memcpy(state_part, line, len);
    state_part[len] = '\0';
    if (!state_csv_parse(state_part, st, why, n)) {
        return false;
    }
    char *end;
    x->blend = strtod(p, &end);
    x->measured = strtod(end + (*end == ','), &end);
    x->hold = strtod(end + (*end == ','), &end);
    if (*end != '\0' && *end != '\n' && *end != '\r') {
        snprintf(why, n, "bad blend,measured,hold columns");
        return false;
    }
    return true;
}

static int32_t to_q(double v, unsigned frac)
{
    return (int32_t)llround(v * (double)(1ull << frac));
}

/* Set the caller's fields of both contexts (as an app would: the fixed core gets Q values). */
static void apply_extras(const extras_t *x, lat_ctx_t *f, latq_ctx_t *qc)
{
    if (!isnan(x->hold)) {
        lat_cycle_hold(f, (float)x->hold);
        latq_cycle_hold(qc, to_q(x->hold, LATQ_DELTA_FRAC));
    }
    f->blend = (float)x->blend;
    qc->blend_q30 = to_q(fmin(fmax(x->blend, -1.0), 1.5), LATQ_UNIT_FRAC);
    f->measured_valid = qc->measured_valid = !isnan(x->measured);
    f->measured_delta_rad = (float)x->measured;
    qc->measured_delta_q28 = qc->measured_valid ? to_q(x->measured, LATQ_ANGLE_FRAC) : 0;
}

static int run_rows(const cores_t *c)
{
    char line[1024], why[160];
    if (fgets(line, sizeof line, stdin) == NULL) {
        return fail("stdin:1: no header");
    }
    line[strcspn(line, "\r\n")] = '\0';
    const bool extended = strcmp(line, EXTRA_HEADER) == 0;
    if (!extended && !state_csv_is_header(line)) {
        return fail("stdin:1: header must be " STATE_CSV_HEADER " or " EXTRA_HEADER);
    }
    print_header("");
    print_header("q_");
    puts("saturations");
    lat_ctx_t fctx;
    latq_ctx_t qctx;
    lat_cycle_reset(&fctx);
    latq_cycle_reset(&qctx);
    for (unsigned long n = 2; fgets(line, sizeof line, stdin) != NULL; n++) {
        lat_state_t st;
        extras_t x = { 1.0, NAN, NAN };
        const bool ok = extended ? parse_extended(line, &st, &x, why, sizeof why)
                                 : state_csv_parse(line, &st, why, sizeof why);
        if (!ok) {
            fprintf(stderr, "latq-compare: stdin:%lu: %s\n", n, why);
            return 2;
        }
        if (c->independent) {
            lat_cycle_reset(&fctx);
            latq_cycle_reset(&qctx);
        }
        apply_extras(&x, &fctx, &qctx);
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
    const uint32_t n_gains = c->table->n_rows * c->table->n_gains;
    int32_t *gains = calloc(n_gains, sizeof *gains);
    latq_traj_point_t *pts = calloc(c->traj->count, sizeof *pts);
    int rc;
    uint32_t bad = 0;
    if (gains == NULL || pts == NULL) {
        rc = fail("out of memory");
    } else if (!latq_vehicle_init(c->veh, &c->qveh)) {
        rc = fail("vehicle does not fit the Q formats");
    } else if (!latq_table_init(c->table, gains, n_gains, &c->qtable)) {
        rc = fail("table does not fit the Q formats");
    } else if (latq_traj_init(c->traj, pts, c->traj->count, &c->qtraj, &bad) != LATQ_TRAJ_OK) {
        fprintf(stderr, "latq-compare: trajectory point %u does not fit the Q formats\n", bad);
        rc = 2;
    } else {
        rc = run_rows(c);
    }
    free(gains);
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
