/*
 * arm_cycle_count.c — benchmark 5 (embedded): instructions per control cycle on a Cortex-M4F and
 * a Cortex-M0 under qemu-system-arm with -icount shift=0 (virtual time advances by a fixed step
 * per instruction), read from SysTick on the core clock. The ticks-per-instruction scale is
 * calibrated in the same run with a loop of a known instruction count, so no board clock is
 * assumed. Runs the test vectors' states (tests/arm/vectors.h) through the fixed and the float
 * core, each REPEAT times, and prints instructions per cycle over semihosting. Instructions,
 * not clock cycles: qemu does not model the pipeline or wait states. Figures only.
 */
#include <stdint.h>

#include "lat_cycle.h"
#include "latq_cycle.h"
#include "latq_traj.h"
#include "latq_vehicle.h"
#include "report.h"
#include "vectors.h"

#define REPEAT 4u

/* SysTick: control/status, reload, current value (ARMv6-M and ARMv7-M alike) */
#define SYST_CSR (*(volatile uint32_t *)0xE000E010u)
#define SYST_RVR (*(volatile uint32_t *)0xE000E014u)
#define SYST_CVR (*(volatile uint32_t *)0xE000E018u)

#define CALIBRATION_LOOPS 1000000u /* two instructions each: subs, bne */

static uint32_t ticks_now(void) { return SYST_CVR; }

/* SysTick counts down from 2^24 − 1; the measured blocks stay far below one wrap (checked) */
static uint32_t ticks_since(uint32_t start) { return (start - ticks_now()) & 0xFFFFFFu; }

/* SysTick ticks for 2·CALIBRATION_LOOPS instructions (plus a handful around the loop) */
static uint32_t calibration_ticks(void)
{
    uint32_t n = CALIBRATION_LOOPS;
    const uint32_t t0 = ticks_now();
#if __ARM_ARCH_ISA_THUMB == 1 /* ARMv6-M: GCC's inline asm is in divided syntax, sub sets flags */
    __asm__ volatile("1: sub %0, #1\n\tbne 1b" : "+l"(n) : : "cc");
#else
    __asm__ volatile("1: subs %0, #1\n\tbne 1b" : "+l"(n) : : "cc");
#endif
    return ticks_since(t0);
}

static void print_figure(const char *what, uint32_t ticks, uint32_t calib, uint32_t cycles)
{
    const uint64_t insns = (uint64_t)ticks * (2u * CALIBRATION_LOOPS) / calib;
    report_text(what);
    report_text(": ");
    report_int((int64_t)(insns / cycles));
    report_text(" instructions per cycle\n");
}

static uint32_t run_float(const lat_table_t *table)
{
    lat_ctx_t ctx;
    lat_cycle_reset(&ctx);
    lat_result_t r;
    const uint32_t t0 = ticks_now();
    for (uint32_t k = 0; k < REPEAT; k++) {
        for (uint32_t n = 0; n < arm_vector_count; n++) {
            lat_cycle_run(&ctx, &arm_vehicle, table, &arm_traj, &arm_vectors[n].state, arm_dt_s,
                          &r);
        }
    }
    return ticks_since(t0);
}

static uint32_t run_fixed(const latq_vehicle_t *veh, const latq_table_t *table,
                          const latq_traj_t *traj)
{
    latq_ctx_t ctx;
    latq_cycle_reset(&ctx);
    latq_result_t r;
    const uint32_t t0 = ticks_now();
    for (uint32_t k = 0; k < REPEAT; k++) {
        for (uint32_t n = 0; n < arm_vector_count; n++) {
            latq_cycle_run(&ctx, veh, table, traj, &arm_vectors[n].state, arm_dt_s, &r);
        }
    }
    return ticks_since(t0);
}

int main(void)
{
    lat_table_t table;
    latq_vehicle_t veh;
    latq_table_t qt;
    latq_traj_t traj;
    if (lat_table_open(&table, arm_table_words, arm_table_bytes) != LAT_TABLE_OK ||
        !latq_vehicle_init(&arm_vehicle, &veh) ||
        !latq_table_init(&table, arm_gains_q24, arm_gains_capacity, &qt) ||
        latq_traj_init(&arm_traj, arm_points_q, arm_points_capacity, &traj, NULL) !=
            LATQ_TRAJ_OK) {
        report_text("arm-cycle-count: set-up failed\n");
        return 1;
    }
    SYST_RVR = 0xFFFFFFu;
    SYST_CVR = 0u;
    SYST_CSR = 0x5u; /* enable, core clock, no interrupt */
    const uint32_t cycles = REPEAT * arm_vector_count;
    const uint32_t calib = calibration_ticks();
    print_figure("fixed core", run_fixed(&veh, &qt, &traj), calib, cycles);
    print_figure("float core", run_float(&table), calib, cycles);
    return 0;
}
