/*
 * lat_vehicle.h — the validity rule for lat_vehicle_t, shared by the float cycle
 * (lat_cycle_run) and the fixed-point one (firmware/core_q/latq_vehicle.h).
 */
#ifndef LAT_VEHICLE_H
#define LAT_VEHICLE_H

#include "lat_types.h"

/**
 * True when a, b, m, iz, max_steer, max_steer_rate are finite > 0, cf, cr finite < 0,
 * preview_time finite ≥ 0, engage_speed finite and theta_ref a known mode. Pure; O(1).
 */
bool lat_vehicle_valid(const lat_vehicle_t *v);

#endif /* LAT_VEHICLE_H */
