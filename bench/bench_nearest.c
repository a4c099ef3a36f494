/*
 * bench_nearest.c — benchmark 2: the nearest-point search per cycle against trajectory length
 * (100, 1 000, 10 000, 100 000 points, 0.1 m apart along a lane change: at most 10 km, inside
 * the fixed core's ±16 km frame), windowed (the search the cycle runs in steady state,
 * LAT_NEAREST_HALF_WINDOW each side of the last match) against
 * the full O(N) search, for the float core and the fixed-point core; and the whole cycle in
 * steady state against a cycle forced to search fully (a new trajectory id every cycle).
 * The vehicle drives along at 10 m/s, 100 Hz (0.1 m a cycle), 0.3 m off the path; the windowed
 * variants run every cycle in order, the full ones (whose cost does not depend on the order)
 * every k-th cycle so that a round visits at most FULL_VISITS points.
 * Prints JSON (bench/nearest.py formats it). Figures only.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "bench_clock.h"
#include "bench_path.h"
#include "lat_cycle.h"
#include "lat_nearest.h"
#include "latq_cycle.h"
#include "latq_nearest.h"
#include "latq_traj.h"
#include "latq_vehicle.h"
#include "table_source.h"
#include "vehicle_file.h"
#include "vehicle_file_load.h"

#define SPACING_M 0.1
#define STEP_M 0.1
#define MAX_CYCLES 20000u
#define ROUNDS 7
#define FULL_VISITS 5000000.0 /* points a full-search variant visits per round, at most */

static const uint32_t LENGTHS[] = { 100u, 1000u, 10000u, 100000u };

typedef struct {
    lat_traj_t traj;
    latq_traj_t qtraj;
    lat_state_t *states;
    int32_t *qx, *qy; /* the states' local positions in Q16 for the fixed search */
    uint32_t cycles;
} drive_t;

/* the cycles cover the path once (up to MAX_CYCLES), so the full search sees every position */
static bool make_drive(uint32_t n, drive_t *d, lat_traj_point_t *pts, latq_traj_point_t *qpts)
{
    for (uint32_t i = 0; i < n; i++) {
        double y, th, kap;
        bench_lane_change(SPACING_M * i, &y, &th, &kap);
        pts[i] = (lat_traj_point_t){ (float)(SPACING_M * i), (float)y, (float)th, (float)kap };
    }
    d->traj = (lat_traj_t){ pts, n, 0, 0, 1 };
    if (latq_traj_init(&d->traj, qpts, n, &d->qtraj, NULL) != LATQ_TRAJ_OK) {
        return false;
    }
    const double length = SPACING_M * (n - 1u);
    d->cycles = (uint32_t)fmin(MAX_CYCLES, length / STEP_M);
    for (uint32_t c = 0; c < d->cycles; c++) {
        double y, th, kap;
        const double x = STEP_M * c * (length / (STEP_M * d->cycles));
        bench_lane_change(x, &y, &th, &kap);
        d->states[c] = (lat_state_t){ (int32_t)lround(x * 1000.0),
                                      (int32_t)lround(y * 1000.0 + 300.0), (float)th, 10.0f,
                                      0.0f, 0.0f };
        d->qx[c] = (int32_t)lround(ldexp(x, LATQ_POS_FRAC));
        d->qy[c] = (int32_t)lround(ldexp(y + 0.3, LATQ_POS_FRAC));
    }
    return true;
}

typedef enum { FLOAT_WINDOW, FLOAT_FULL, FIXED_WINDOW, FIXED_FULL, CYCLE_WINDOW, CYCLE_FULL,
               N_VARIANTS } variant_t;

static uint32_t sink; /* keeps the searches' results alive */

static double run(const drive_t *d, variant_t v, const lat_vehicle_t *veh,
                  const lat_table_t *table, uint32_t *fallbacks)
{
    lat_ctx_t ctx;
    latq_ctx_t qctx;
    lat_cycle_reset(&ctx);
    latq_cycle_reset(&qctx);
    lat_traj_t traj = d->traj;
    lat_result_t out;
    *fallbacks = 0;
    const bool full = v == FLOAT_FULL || v == FIXED_FULL || v == CYCLE_FULL;
    const uint32_t stride =
        full ? (uint32_t)fmax(1.0, (double)d->cycles * d->traj.count / FULL_VISITS) : 1u;
    uint32_t runs = 0;
    const double t0 = bench_now_ns();
    for (uint32_t c = 0; c < d->cycles; c += stride, runs++) {
        const float x = (float)d->states[c].x_mm / 1000.0f, y = (float)d->states[c].y_mm / 1000.0f;
        switch (v) {
        case FLOAT_WINDOW: {
            const lat_nearest_t r = lat_nearest_find(&d->traj, &ctx, x, y);
            ctx = (lat_ctx_t){ .match_index = r.index, .traj_id = 1u, .have_match = true };
            *fallbacks += r.full_search;
            sink += r.index;
            break;
        }
        case FLOAT_FULL:
            sink += lat_nearest_in_range(d->traj.points, 0, d->traj.count - 1u, x, y).index;
            break;
        case FIXED_WINDOW: {
            const latq_nearest_t r = latq_nearest_find(&d->qtraj, &qctx, d->qx[c], d->qy[c]);
            qctx = (latq_ctx_t){ .match_index = r.index, .traj_id = 1u, .have_match = true };
            *fallbacks += r.full_search;
            sink += r.index;
            break;
        }
        case FIXED_FULL:
            sink += latq_nearest_in_range(d->qtraj.points, 0, d->qtraj.count - 1u, d->qx[c],
                                          d->qy[c]).index;
            break;
        case CYCLE_WINDOW:
        case CYCLE_FULL:
            traj.id = v == CYCLE_FULL ? c + 2u : 1u;
            *fallbacks += (lat_cycle_run(&ctx, veh, table, &traj, &d->states[c], 0.01f, &out) &
                           LAT_FLAG_FULL_SEARCH) != 0u;
            break;
        case N_VARIANTS:
            break;
        }
    }
    return (bench_now_ns() - t0) / runs;
}

int main(int argc, char **argv)
{
    if (argc != 5) {
        fputs("usage: bench-nearest --vehicle V.toml --table T.bin\n", stderr);
        return 1;
    }
    char err[256];
    vehicle_file_t vf;
    table_source_t src;
    if (!vehicle_file_load(argv[2], &vf, err, sizeof err) ||
        !table_source_load(argv[4], &src, err, sizeof err)) {
        fprintf(stderr, "bench-nearest: %s\n", err);
        return 2;
    }
    const uint32_t max_n = LENGTHS[sizeof LENGTHS / sizeof LENGTHS[0] - 1u];
    lat_traj_point_t *pts = calloc(max_n, sizeof *pts);
    latq_traj_point_t *qpts = calloc(max_n, sizeof *qpts);
    drive_t d = { .states = calloc(MAX_CYCLES, sizeof(lat_state_t)),
                  .qx = calloc(MAX_CYCLES, sizeof(int32_t)),
                  .qy = calloc(MAX_CYCLES, sizeof(int32_t)) };
    if (pts == NULL || qpts == NULL || d.states == NULL || d.qx == NULL || d.qy == NULL) {
        fputs("bench-nearest: out of memory\n", stderr);
        return 2;
    }
    static const char *const NAMES[N_VARIANTS] = { "float_window", "float_full", "fixed_window",
                                                   "fixed_full", "cycle_window", "cycle_full" };
    printf("{\"half_window\": %u, \"rows\": [", LAT_NEAREST_HALF_WINDOW);
    for (size_t i = 0; i < sizeof LENGTHS / sizeof LENGTHS[0]; i++) {
        if (!make_drive(LENGTHS[i], &d, pts, qpts)) {
            fputs("bench-nearest: trajectory conversion failed\n", stderr);
            return 2;
        }
        double t[N_VARIANTS][ROUNDS];
        uint32_t fb[N_VARIANTS];
        for (int r = 0; r < ROUNDS; r++) {
            for (int v = 0; v < N_VARIANTS; v++) {
                t[v][r] = run(&d, (variant_t)v, &vf.vehicle, &src.table, &fb[v]);
            }
        }
        printf("%s\n  {\"points\": %u, \"cycles\": %u", i == 0 ? "" : ",", LENGTHS[i], d.cycles);
        for (int v = 0; v < N_VARIANTS; v++) {
            printf(", \"%s_ns\": %.1f, \"%s_fallbacks\": %u", NAMES[v], bench_min(t[v], ROUNDS),
                   NAMES[v], fb[v]);
        }
        printf("}");
    }
    printf("\n], \"sink\": %u}\n", sink);
    free(pts);
    free(qpts);
    free(d.states);
    free(d.qx);
    free(d.qy);
    table_source_release(&src);
    return 0;
}
