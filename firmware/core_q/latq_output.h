/*
 * latq_output.h — δ = −K·e + δ_f and its limits in Q (lat_output.h's rules).
 *
 * K·e: the four products (Q24 gains times Q16/Q20/Q29/Q24 errors) are taken to a common Q40
 * in int64 (k1·e_d is Q40 exactly; the others are rounded there), summed with saturation, and
 * δ_f − K·e is rounded once into Q24 (saturating at ±128 rad, counted).
 */
#ifndef LATQ_OUTPUT_H
#define LATQ_OUTPUT_H

#include "latq_errors.h"
#include "latq_types.h"

/** −K·e + δ_f (rad, Q24). Pure apart from *sat; cost: four 32×32→64 multiplies. */
int32_t latq_output_command_q24(const int32_t k_q24[LAT_N_STATES], const latq_errors_t *e,
                                int32_t delta_ff_q24, uint32_t *sat);

/**
 * Clamp to ±max_steer (LAT_FLAG_ANGLE_LIMIT), then limit the change from last_delta to
 * ±max_steer_rate·dt (LAT_FLAG_RATE_LIMIT); other bits of *flags kept. Q24 rad, rate Q24 rad/s,
 * dt Q24 s (> 0). Pure apart from *flags and *sat; O(1).
 */
int32_t latq_output_limit_q24(int32_t delta_q24, int32_t last_delta_q24, int32_t max_steer_q24,
                              int32_t max_steer_rate_q24, int32_t dt_q24, uint32_t *flags,
                              uint32_t *sat);

#endif /* LATQ_OUTPUT_H */
