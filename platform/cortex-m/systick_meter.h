/*
 * systick_meter.h — count instructions on qemu-system-arm with -icount shift=0 (virtual time
 * advances a fixed step per instruction): SysTick on the core clock, scaled by a calibration
 * loop of known length run first. Without -icount the figures are meaningless, not wrong.
 * The same method as bench/arm_cycle_count.c (core-only figures).
 */
#ifndef SYSTICK_METER_H
#define SYSTICK_METER_H

#include <stdint.h>

/** Start SysTick (free-running, no interrupt) and calibrate. */
void systick_meter_start(void);

/** The current SysTick value (counts down, 24 bits). */
uint32_t systick_meter_now(void);

/** Ticks from `start` to now; blocks must stay below 2^24 ticks. */
uint32_t systick_meter_since(uint32_t start);

/** Instructions in `ticks` by the calibration. */
uint64_t systick_meter_instructions(uint64_t ticks);

#endif /* SYSTICK_METER_H */
