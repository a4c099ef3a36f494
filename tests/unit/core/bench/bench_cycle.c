/*
 * bench_cycle.c — time per lat_cycle_run on a 5000-point lane-change trajectory, in steady
 * state (windowed search) and with a new trajectory id every cycle (full search each time).
 * Prints figures only; correctness lives in the unit tests.
 */
#include <math.h>
#include <stdio.h>
#include <string.h>
#include <time.h>

#include "../core_test.h"
#include "lat_cycle.h"

#define N_POINTS 5000u
#define N_CYCLES 20000u

static double gain(double v, unsigned i) { return 0.1 * (i + 1) * (1.0 + 0.01 * v); }

static double now_s(void)
{
    struct timespec ts;
    if (clock_gettime(CLOCK_MONOTONIC, &ts) != 0) {
        return NAN;
    }
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static lat_state_t states[N_CYCLES];

static double run(const lat_table_t *table, lat_traj_point_t *pts, bool new_id_each_cycle)
{
    const lat_vehicle_t veh = test_sedan();
    lat_traj_t traj = { pts, N_POINTS, 0, 0, 1 };
    lat_ctx_t ctx;
    lat_cycle_reset(&ctx);
    lat_result_t out;
    const double t0 = now_s();
    for (uint32_t c = 0; c < N_CYCLES; c++) {
        traj.id = new_id_each_cycle ? c + 2u : 1u;
        lat_cycle_run(&ctx, &veh, table, &traj, &states[c], 0.01f, &out);
    }
    return (now_s() - t0) / N_CYCLES;
}

int main(void)
{
    static uint32_t words[1024];
    static lat_traj_point_t pts[N_POINTS];
    const test_segment_t seg[] = { { 0.01, 0.5, 101 } };
    lat_table_t table;
    const size_t len = test_table_build(words, sizeof words, seg, 1, gain);
    if (lat_table_open(&table, words, len) != LAT_TABLE_OK) {
        fprintf(stderr, "bench: test table did not open\n");
        return 1;
    }
    test_rng_t rng = { 3 };
    const test_path_t lane = { TEST_PATH_LANE_CHANGE, 0 };
    test_path_points(&lane, 0.0, 0.25, N_POINTS, 0.0, &rng, pts);
    for (uint32_t c = 0; c < N_CYCLES; c++) { /* 0.3 m left of the path at 10 m/s, 100 Hz */
        const test_path_sample_t p = test_path_at(&lane, 5.0 + 0.05 * c);
        states[c] = (lat_state_t){ (int32_t)lround(1000.0 * p.x), (int32_t)lround(1000.0 * p.y + 300.0),
                                   (float)p.theta, 10.0f, 0.0f, 0.0f };
    }
    const double windowed = run(&table, pts, false);
    const double full = run(&table, pts, true);
    printf("lat_cycle_run, %u points: windowed %.0f ns/cycle, full search %.0f ns/cycle\n",
           N_POINTS, windowed * 1e9, full * 1e9);
    return 0;
}
