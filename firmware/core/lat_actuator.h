/*
 * lat_actuator.h — the core's model of the steering actuator (EPS): the commands it has been
 * sent and its estimate of the road-wheel angle δ, for the dare-actuator law's augmented state.
 *
 * The EPS turns the command u into δ after a transport delay D and a first-order lag τ. At the
 * table's period ts, with D = m·ts + θ (0 ≤ θ < ts), that is exactly (ZOH)
 *   δ[k+1] = φ·δ[k] + g0·u[k−m] + g1·u[k−m−1]
 *   φ = e^{−ts/τ},  g0 = 1 − e^{−(ts−θ)/τ},  g1 = e^{−(ts−θ)/τ}·(1 − e^{−θ/τ})
 * (φ + g0 + g1 = 1: unit DC gain). The coefficients come with the gain table (lat_table.h), so
 * the core needs no exp. u[k−0] is this cycle's command; u[k−j], j ≥ 1, is hist[j−1] with
 * hist = [u[k−1], u[k−2], …, u[k−LAT_MAX_DELAY_STATES]] as sent (after the limits).
 */
#ifndef LAT_ACTUATOR_H
#define LAT_ACTUATOR_H

#include "lat_types.h"

typedef struct {
    float phi;  /**< e^{−ts/τ}, (0, 1) */
    float g0;   /**< weight of u[k−m] */
    float g1;   /**< weight of u[k−m−1]; 0 when D is a whole number of periods */
    uint32_t m; /**< whole periods of delay, ≤ LAT_MAX_DELAY_STATES (g1 = 0 when it is equal) */
} lat_actuator_model_t;

/**
 * δ[k+1] from the estimate δ[k] = `delta_rad`, this cycle's command `u_rad` and the history of
 * earlier ones. With m = LAT_MAX_DELAY_STATES the g1 term (which would need one command more
 * than is kept) is left out: the table guarantees g1 = 0 there. Pure; cost: 3 multiply-adds.
 */
float lat_actuator_next_rad(const lat_actuator_model_t *model, float delta_rad, float u_rad,
                            const float hist_rad[LAT_MAX_DELAY_STATES]);

/** Shift the history by one cycle: hist = [u_rad, hist[0], …, hist[N−2]]. Cost O(N). */
void lat_actuator_push(float hist_rad[LAT_MAX_DELAY_STATES], float u_rad);

#endif /* LAT_ACTUATOR_H */
