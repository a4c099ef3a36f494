/*
 * state_csv.h — one row of latctl-step's state CSV (header `x,y,phi,vx,vy,yaw_rate`: map-frame
 * metres, rad, body-frame m/s, rad/s) as the core's lat_state_t.
 */
#ifndef STATE_CSV_H
#define STATE_CSV_H

#include <stdbool.h>
#include <stddef.h>

#include "lat_types.h"

#define STATE_CSV_HEADER "x,y,phi,vx,vy,yaw_rate"

/** True when `line` (newline and CR stripped or not) is exactly STATE_CSV_HEADER. */
bool state_csv_is_header(const char *line);

/**
 * Parse one row. x and y must be finite and within the int32-mm frame (±2147 km); they are
 * rounded to the nearest mm, half to even (as Python's round()). phi, vx, vy, yaw_rate may be
 * any number strtod reads, including nan and inf, so a replay can exercise the core's input
 * checks; they are rounded to float32. False with a reason in `why` otherwise.
 */
bool state_csv_parse(const char *line, lat_state_t *out, char *why, size_t why_len);

#endif /* STATE_CSV_H */
