/*
 * lat_output.h — the steering command and its limits, for both kinds of gain table:
 * - CARE/DARE (the lecture's law): δ = −K·e + δ_f, then angle and rate limits;
 * - DARE-ACTUATOR: the command increment Δu = −K·x̃ on the augmented state
 *     x̃ = [clamp(e_d, ±e_max)·α, ė_d·α, (e_φ − e_φ_ss)·α, ė_φ·α, δ̂ − δ_ss, c_0 − δ_ss, …,
 *          c_{n_delay−1} − δ_ss]
 *   (c = the commands already sent, δ̂ the road-wheel angle estimate, δ_ss/e_φ_ss the steady
 *   state of lat_target.h, α the engage blend), then the rate limit on Δu and the angle limit
 *   on u = c_0 + Δu. The rate limit is a limit on the model's input, so saturating it leaves
 *   the augmented state true (no windup); e_max bounds how hard a large offset is steered at.
 */
#ifndef LAT_OUTPUT_H
#define LAT_OUTPUT_H

#include "lat_types.h"

/** −K·e + δ_f (rad). Pure; cost: 4 multiply-adds. */
float lat_output_command(const float k[LAT_N_STATES], const float e[LAT_N_STATES],
                         float delta_ff_rad);

/**
 * Limit `delta_rad`: first clamp it to ±max_steer_rad (sets LAT_FLAG_ANGLE_LIMIT in *flags
 * when it acted), then limit its change from `last_delta_rad` to ±max_steer_rate_rad_s·dt_s
 * (sets LAT_FLAG_RATE_LIMIT when it acted). Other bits of *flags are kept. Expects finite
 * inputs with max_steer_rad > 0, max_steer_rate_rad_s > 0, dt_s > 0 (lat_cycle_run checks);
 * if last_delta_rad lies outside ±max_steer_rad the result walks back towards the range at the
 * rate limit. Pure apart from *flags; cost O(1).
 */
float lat_output_limit(float delta_rad, float last_delta_rad, float max_steer_rad,
                       float max_steer_rate_rad_s, float dt_s, uint32_t *flags);

/** What the dare-actuator law is evaluated on (all rad unless named). */
typedef struct {
    const float *e;        /**< e_d, ė_d, e_φ, ė_φ (LAT_N_STATES) */
    float e_phi_ss_rad;
    float e_d_max_m;       /**< the lateral-error feedback clamp, > 0 */
    float blend;           /**< α ∈ [0, 1] */
    float delta_hat_rad;   /**< road-wheel angle estimate */
    float delta_ss_rad;
    const float *hist_rad; /**< u[k−1], u[k−2], … (≥ n_delay entries) */
    uint32_t n_delay;      /**< ≤ LAT_MAX_DELAY_STATES */
} lat_output_augmented_t;

/**
 * Δu = −K·x̃ (rad per cycle) with x̃ as above; `k` holds 5 + n_delay gains in x's order. Pure;
 * cost: 5 + n_delay multiply-adds.
 */
float lat_output_increment(const float *k, const lat_output_augmented_t *in);

/**
 * Limit an increment: clamp `du_rad` to ±max_steer_rate_rad_s·dt_s (LAT_FLAG_RATE_LIMIT), then
 * clamp c0_rad + du to ±max_steer_rad (LAT_FLAG_ANGLE_LIMIT); other bits of *flags are kept.
 * Expects finite inputs with positive limits and dt (lat_cycle_run checks). If c0 lies outside
 * ±max_steer the result is the limit itself. Pure apart from *flags; O(1).
 */
float lat_output_limit_increment(float du_rad, float c0_rad, float max_steer_rad,
                                 float max_steer_rate_rad_s, float dt_s, uint32_t *flags);

#endif /* LAT_OUTPUT_H */
