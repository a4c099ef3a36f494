/*
 * latq_output.h — the lecture law δ = −K·e + δ_f and the dare-actuator increment law, with their
 * limits, in Q (lat_output.h's rules).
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

/** What the dare-actuator law is evaluated on (lat_output_augmented_t in Q). */
typedef struct {
    const latq_errors_t *e;
    int32_t e_phi_ss_q29;
    int32_t e_d_max_q16;      /**< the lateral-error feedback clamp, > 0 */
    int32_t blend_q30;        /**< α ∈ [0, 2^30] */
    int32_t delta_hat_q28;
    int32_t delta_ss_q28;
    const int32_t *hist_q28;  /**< u[k−1], … (≥ n_delay entries) */
    uint32_t n_delay;
} latq_output_augmented_t;

/**
 * Δu = −K·x̃ in Q28 rad (lat_output.h's x̃): each error term is weighted by α first (Q30
 * multiply, rounded back to its own format), every product k·x̃_i is taken to Q40 as in the
 * lecture law, summed in int64 with saturation and rounded once to Q28. Pure apart from *sat;
 * cost: 4 + 5 + n_delay 32×32→64 multiplies.
 */
int32_t latq_output_increment_q28(const int32_t *k_q24, const latq_output_augmented_t *in,
                                  uint32_t *sat);

/**
 * Clamp Δu to ±max_steer_rate·dt (LAT_FLAG_RATE_LIMIT), then c0 + Δu to ±max_steer
 * (LAT_FLAG_ANGLE_LIMIT); Q28 angles, max_steer Q24 (< 8 rad), rate and dt Q24. Pure apart
 * from *flags and *sat; O(1).
 */
int32_t latq_output_limit_increment_q28(int32_t du_q28, int32_t c0_q28, int32_t max_steer_q24,
                                        int32_t max_steer_rate_q24, int32_t dt_q24,
                                        uint32_t *flags, uint32_t *sat);

#endif /* LATQ_OUTPUT_H */
