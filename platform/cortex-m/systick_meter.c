/* systick_meter.c — instruction counts from SysTick under qemu -icount (see systick_meter.h). */
#include "systick_meter.h"

#define SYST_CSR (*(volatile uint32_t *)0xE000E010u)
#define SYST_RVR (*(volatile uint32_t *)0xE000E014u)
#define SYST_CVR (*(volatile uint32_t *)0xE000E018u)

#define CALIBRATION_LOOPS 100000u

static uint32_t calib_ticks; /* ticks for 2·CALIBRATION_LOOPS instructions */

uint32_t systick_meter_now(void)
{
    return SYST_CVR;
}

uint32_t systick_meter_since(uint32_t start)
{
    return (start - SYST_CVR) & 0xFFFFFFu;
}

void systick_meter_start(void)
{
    SYST_RVR = 0xFFFFFFu;
    SYST_CVR = 0u;
    SYST_CSR = 0x5u; /* enable, core clock, no interrupt */
    uint32_t n = CALIBRATION_LOOPS;
    const uint32_t t0 = systick_meter_now();
    /* two instructions per iteration */
#if __ARM_ARCH_ISA_THUMB == 1 /* ARMv6-M: GCC's inline asm is in divided syntax, sub sets flags */
    __asm__ volatile("1: sub %0, #1\n\tbne 1b" : "+l"(n) : : "cc");
#else
    __asm__ volatile("1: subs %0, #1\n\tbne 1b" : "+l"(n) : : "cc");
#endif
    calib_ticks = systick_meter_since(t0);
}

uint64_t systick_meter_instructions(uint64_t ticks)
{
    return calib_ticks == 0u ? 0u : ticks * (2u * CALIBRATION_LOOPS) / calib_ticks;
}
