/*
 * bench_dare.c — benchmark 1: one control cycle with the offline gain table against the same
 * cycle that first solves the DARE online, Apollo-style (dare_online.h: Tustin model, P = Q,
 * 150 iterations cap, 0.01 tolerance), and against an online solve run to convergence; at 1, 5,
 * 10 and 30 m/s, along a lane change. Figures only (bench/cycle_cost.py formats them).
 *
 *   bench-dare time  --vehicle V.toml --table T.bin   ns per cycle (best of 25 rounds), as JSON
 *   bench-dare count --vehicle V.toml --table T.bin   one block per variant and speed between
 *                                                     callgrind client requests (run it under
 *                                                     valgrind --tool=callgrind
 *                                                     --collect-atstart=no)
 * The "time" output also holds iterations and the capped gains' distance from converged ones.
 */
#include <math.h>
#include <stdio.h>
#include <string.h>
#include <valgrind/callgrind.h>

#include "bench_clock.h"
#include "bench_path.h"
#include "dare_online.h"
#include "lat_cycle.h"
#include "latq_cycle.h"
#include "latq_traj.h"
#include "latq_vehicle.h"
#include "table_source.h"
#include "vehicle_file.h"
#include "vehicle_file_load.h"

#define N_PTS 4000u     /* 0.25 m apart: a 1 km lane change */
#define N_STATES 2000u  /* states of one drive */
#define CAP_ITER 150u   /* Apollo's defaults */
#define CAP_TOL 0.01
#define CONV_TOL 1e-9   /* on |ΔP| (P entries are O(10..1e4)): converged to ~1e-12 relative */
#define CONV_MAX 10000000u
#define ROUNDS 25

static const float SPEEDS[] = { 1.0f, 5.0f, 10.0f, 30.0f };
#define N_SPEEDS (sizeof SPEEDS / sizeof SPEEDS[0])
/* a typical error state for the "steering difference" figure: 0.5 m, 0.1 m/s, 0.05 rad,
 * 0.01 rad/s */
static const double E_TYPICAL[LAT_N_STATES] = { 0.5, 0.1, 0.05, 0.01 };

typedef struct {
    const lat_vehicle_t *veh;
    const lat_table_t *table;
    lat_traj_t traj;
    latq_vehicle_t qveh;
    latq_table_t qtable;
    latq_traj_t qtraj;
    double q[LAT_N_STATES], r, ts;
    lat_state_t states[N_STATES];
} bench_t;

static lat_traj_point_t points[N_PTS];
static latq_traj_point_t qpoints[N_PTS];
static int32_t qgains[1024 * LAT_MAX_GAINS];

static void make_drive(bench_t *b, float speed)
{
    for (uint32_t i = 0; i < N_STATES; i++) {
        double y, th, kap;
        const double x = 5.0 + (double)speed * 0.01 * (double)i;
        bench_lane_change(x, &y, &th, &kap);
        /* 0.2 m left of the path, heading 0.02 rad off */
        b->states[i] = (lat_state_t){ (int32_t)lround(x * 1000.0),
                                      (int32_t)lround(y * 1000.0 + 200.0), (float)(th + 0.02),
                                      speed, 0.0f, (float)(kap * (double)speed) };
    }
}

/* the variants; noinline so callgrind and the timer see exactly one call each */
__attribute__((noinline)) static void cycles_table(const bench_t *b, uint32_t n)
{
    lat_ctx_t ctx;
    lat_cycle_reset(&ctx);
    lat_result_t out;
    for (uint32_t i = 0; i < n; i++) {
        lat_cycle_run(&ctx, b->veh, b->table, &b->traj, &b->states[i % N_STATES], 0.01f, &out);
    }
}

__attribute__((noinline)) static void cycles_fixed(const bench_t *b, uint32_t n)
{
    latq_ctx_t ctx;
    latq_cycle_reset(&ctx);
    latq_result_t out;
    for (uint32_t i = 0; i < n; i++) {
        latq_cycle_run(&ctx, &b->qveh, &b->qtable, &b->qtraj, &b->states[i % N_STATES], 0.01f,
                       &out);
    }
}

/* the same cycle, plus the model, its discretisation and the Riccati iteration first */
__attribute__((noinline)) static dare_gain_t cycles_online(const bench_t *b, uint32_t n,
                                                           double tol, unsigned max_iter)
{
    lat_ctx_t ctx;
    lat_cycle_reset(&ctx);
    lat_result_t out;
    dare_gain_t g = { 0 };
    for (uint32_t i = 0; i < n; i++) {
        const lat_state_t *s = &b->states[i % N_STATES];
        dare_model_t m;
        if (dare_tustin_model(b->veh, s->vx_m_s, b->ts, &m)) {
            g = dare_solve(&m, b->q, b->r, tol, max_iter);
        }
        lat_cycle_run(&ctx, b->veh, b->table, &b->traj, s, 0.01f, &out);
    }
    return g;
}

static double time_ns(void (*fn)(const bench_t *, uint32_t), const bench_t *b, uint32_t n)
{
    const double t0 = bench_now_ns();
    fn(b, n);
    return (bench_now_ns() - t0) / n;
}

static double time_online_ns(const bench_t *b, uint32_t n, double tol, unsigned max_iter)
{
    const double t0 = bench_now_ns();
    (void)cycles_online(b, n, tol, max_iter);
    return (bench_now_ns() - t0) / n;
}

static double rel_diff(const double *a, const double *ref, double *steer_diff)
{
    double num = 0.0, den = 0.0, steer = 0.0;
    for (int i = 0; i < LAT_N_STATES; i++) {
        num = fmax(num, fabs(a[i] - ref[i]));
        den = fmax(den, fabs(ref[i]));
        steer += (a[i] - ref[i]) * E_TYPICAL[i];
    }
    *steer_diff = fabs(steer);
    return num / den;
}

static void time_speed(bench_t *b, float v, int first)
{
    make_drive(b, v);
    double t_tab[ROUNDS], t_fix[ROUNDS], t_cap[ROUNDS], t_conv[ROUNDS];
    for (int r = 0; r < ROUNDS; r++) { /* interleaved, so drift hits every variant alike */
        t_tab[r] = time_ns(cycles_table, b, N_STATES);
        t_fix[r] = time_ns(cycles_fixed, b, N_STATES);
        t_cap[r] = time_online_ns(b, 20, CAP_TOL, CAP_ITER);
        t_conv[r] = time_online_ns(b, 1, CONV_TOL, CONV_MAX);
    }
    dare_model_t m;
    (void)dare_tustin_model(b->veh, v, b->ts, &m);
    const dare_gain_t cap = dare_solve(&m, b->q, b->r, CAP_TOL, CAP_ITER);
    const dare_gain_t conv = dare_solve(&m, b->q, b->r, CONV_TOL, CONV_MAX);
    float kt[LAT_MAX_GAINS];
    lat_table_gain_at(b->table, v, kt);
    const double ktab[LAT_N_STATES] = { kt[0], kt[1], kt[2], kt[3] };
    double steer_cap, steer_tab;
    const double rel_cap = rel_diff(cap.k, conv.k, &steer_cap);
    const double rel_tab = rel_diff(ktab, conv.k, &steer_tab);
    printf("%s{\"v\": %g, \"table_ns\": %.1f, \"fixed_ns\": %.1f, \"capped_ns\": %.1f, "
           "\"converged_ns\": %.1f, \"capped_iter\": %u, \"capped_converged\": %s, "
           "\"converged_iter\": %u, \"converged_converged\": %s, \"capped_rel\": %.3e, "
           "\"capped_steer_rad\": %.3e, \"table_rel\": %.3e, \"table_steer_rad\": %.3e, "
           "\"k_capped\": [%.6g, %.6g, %.6g, %.6g], \"k_converged\": [%.6g, %.6g, %.6g, %.6g]}",
           first ? "" : ",\n  ", (double)v, bench_min(t_tab, ROUNDS),
           bench_min(t_fix, ROUNDS), bench_min(t_cap, ROUNDS),
           bench_min(t_conv, ROUNDS), cap.iterations, cap.converged ? "true" : "false",
           conv.iterations, conv.converged ? "true" : "false", rel_cap, steer_cap, rel_tab,
           steer_tab, cap.k[0], cap.k[1], cap.k[2], cap.k[3], conv.k[0], conv.k[1], conv.k[2],
           conv.k[3]);
}

/* one dump per block: label "variant speed cycles" (bench/cycle_cost.py divides) */
static void count_block(const char *variant, float v, uint32_t n, const bench_t *b)
{
    char label[64];
    snprintf(label, sizeof label, "%s %g %u", variant, (double)v, n);
    CALLGRIND_TOGGLE_COLLECT;
    if (strcmp(variant, "table") == 0) {
        cycles_table(b, n);
    } else if (strcmp(variant, "fixed") == 0) {
        cycles_fixed(b, n);
    } else if (strcmp(variant, "capped") == 0) {
        (void)cycles_online(b, n, CAP_TOL, CAP_ITER);
    } else {
        (void)cycles_online(b, n, CONV_TOL, CONV_MAX);
    }
    CALLGRIND_TOGGLE_COLLECT;
    CALLGRIND_DUMP_STATS_AT(label);
}

static int setup(bench_t *b, const char *veh_path, const char *table_path, vehicle_file_t *vf,
                 table_source_t *src)
{
    char err[256];
    if (!vehicle_file_load(veh_path, vf, err, sizeof err) ||
        !table_source_load(table_path, src, err, sizeof err)) {
        fprintf(stderr, "bench-dare: %s\n", err);
        return 2;
    }
    b->veh = &vf->vehicle;
    b->table = &src->table;
    /* the online solve is the 4-state DARE: it takes the table's first weight row */
    for (int i = 0; i < LAT_N_STATES; i++) {
        b->q[i] = (double)src->table.params.q[0][i];
    }
    b->r = (double)src->table.params.r[0];
    b->ts = (double)src->table.params.ts_s;
    for (uint32_t i = 0; i < N_PTS; i++) {
        double y, th, kap;
        bench_lane_change(0.25 * i, &y, &th, &kap);
        points[i] = (lat_traj_point_t){ (float)(0.25 * i), (float)y, (float)th, (float)kap };
    }
    b->traj = (lat_traj_t){ points, N_PTS, 0, 0, 1 };
    if (!latq_vehicle_init(b->veh, &b->qveh) ||
        !latq_table_init(b->table, qgains, 1024 * LAT_MAX_GAINS, &b->qtable) ||
        latq_traj_init(&b->traj, qpoints, N_PTS, &b->qtraj, NULL) != LATQ_TRAJ_OK) {
        fprintf(stderr, "bench-dare: fixed-point conversion failed\n");
        return 2;
    }
    return 0;
}

int main(int argc, char **argv)
{
    if (argc != 6 || strcmp(argv[2], "--vehicle") != 0 || strcmp(argv[4], "--table") != 0 ||
        (strcmp(argv[1], "time") != 0 && strcmp(argv[1], "count") != 0)) {
        fputs("usage: bench-dare time|count --vehicle V.toml --table T.bin\n", stderr);
        return 1;
    }
    static bench_t b;
    vehicle_file_t vf;
    table_source_t src;
    const int rc = setup(&b, argv[3], argv[5], &vf, &src);
    if (rc != 0) {
        return rc;
    }
    if (strcmp(argv[1], "time") == 0) {
        printf("{\"cap_iter\": %u, \"cap_tol\": %g, \"conv_tol\": %g, \"rows\": [\n  ", CAP_ITER,
               CAP_TOL, CONV_TOL);
        for (size_t i = 0; i < N_SPEEDS; i++) {
            time_speed(&b, SPEEDS[i], i == 0);
        }
        puts("\n]}");
    } else {
        for (size_t i = 0; i < N_SPEEDS; i++) {
            make_drive(&b, SPEEDS[i]);
            count_block("table", SPEEDS[i], 1000, &b);
            count_block("fixed", SPEEDS[i], 1000, &b);
            count_block("capped", SPEEDS[i], 20, &b);
            count_block("converged", SPEEDS[i], 1, &b);
        }
    }
    table_source_release(&src);
    return 0;
}
