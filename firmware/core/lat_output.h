/*
 * lat_output.h — the steering command δ = −K·e + δ_f and its limits.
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

#endif /* LAT_OUTPUT_H */
