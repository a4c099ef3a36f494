/*
 * size_main.c — the smallest image that runs one core: start-up conversion (fixed) or table
 * validation, and one cycle, with inputs the compiler cannot see (so nothing is optimised
 * away). Linked once per core and target (LATQ_SIZE_FIXED selects the fixed core) for the size
 * report: it shows what a firmware pays for each core including the library code it pulls in
 * (the float core's sinf/cosf/roundf from newlib's libm, the fixed core's 64-bit helpers from
 * libgcc, soft-float on the M0). Never run.
 */
#include <stdint.h>

#include "lat_cycle.h"
#if defined(LATQ_SIZE_FIXED)
#include "latq_cycle.h"
#include "latq_traj.h"
#include "latq_vehicle.h"
#endif

/* where a firmware would have its inputs; volatile, so the calls below must stay */
volatile uintptr_t size_inputs[6];

int main(void)
{
    const lat_vehicle_t *veh = (const lat_vehicle_t *)size_inputs[0];
    const lat_traj_t *traj = (const lat_traj_t *)size_inputs[1];
    const lat_state_t *state = (const lat_state_t *)size_inputs[2];
    lat_table_t table;
    if (lat_table_open(&table, (const void *)size_inputs[3], size_inputs[4]) != LAT_TABLE_OK) {
        return 1;
    }
#if defined(LATQ_SIZE_FIXED)
    int32_t *gains = (int32_t *)size_inputs[5];
    latq_traj_point_t *pts = (latq_traj_point_t *)size_inputs[5];
    latq_vehicle_t qv;
    latq_table_t qt;
    latq_traj_t qtraj;
    latq_ctx_t ctx;
    latq_result_t r;
    if (!latq_vehicle_init(veh, &qv) || !latq_table_init(&table, gains, 1024, &qt) ||
        latq_traj_init(traj, pts, 4096, &qtraj, NULL) != LATQ_TRAJ_OK) {
        return 1;
    }
    latq_cycle_reset(&ctx);
    return (int)latq_cycle_run(&ctx, &qv, &qt, &qtraj, state, 0.01f, &r);
#else
    lat_ctx_t ctx;
    lat_result_t r;
    lat_cycle_reset(&ctx);
    return (int)lat_cycle_run(&ctx, veh, &table, traj, state, 0.01f, &r);
#endif
}
