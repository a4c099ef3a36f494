/*
 * latq_vehicle.h — the vehicle and controller parameters converted once into Q formats.
 */
#ifndef LATQ_VEHICLE_H
#define LATQ_VEHICLE_H

#include "latq_types.h"

/**
 * Fill `out` from `veh` (call once at start-up; the cycle only reads `out`). Returns false,
 * leaving `out` zeroed, when `veh` is invalid by lat_cycle_run's rules (lat_cycle.h: a, b, m,
 * iz, limits finite > 0, cf, cr finite < 0, preview time finite ≥ 0, engage speed finite, a
 * known theta_ref) or a value does not fit its Q format (latq_types.h: e.g. max steer ≥ 8 rad,
 * a + b ≥ 128 m, |(m/(a+b))·(b/cf)| ≥ 0.125 s²/m). The understeer coefficients are computed in
 * float32 here (the only float arithmetic besides the table and trajectory conversions).
 * max_steer must be below 8 rad (the dare-actuator law's Q28 angles); max_feedback_lat_error
 * becomes Q16 m when it is finite > 0 and 0 (refused by a dare-actuator table) otherwise.
 * Cost O(1).
 */
bool latq_vehicle_init(const lat_vehicle_t *veh, latq_vehicle_t *out);

#endif /* LATQ_VEHICLE_H */
