/*
 * vehicle_file.h — the vehicle file (tables/NAME.toml): a strict, small TOML subset.
 *
 * Grammar, one item per line:
 *   key = number            e.g.  cf = -110000     (decimal, optional sign/fraction/exponent)
 *   key = "string"          e.g.  method = "care"  (no escapes)
 *   key = [n, n, …]         e.g.  q = [1, 1, 1, 1] (one line)
 *   key = [[n, …], [n, …]]  e.g.  q = [[1, 0, 1, 0], [0.5, 0, 1, 0]] (one line; q only)
 *   # comment               (also after a value); blank lines
 * No tables ([section]), no multi-line values, no duplicate keys. Keys without a default below
 * are required, except grid_step, which is required with grid = "uniform" and refused with
 * grid = "auto".
 *
 *   key             unit    range                     meaning
 *   a, b            m       > 0                       CoG to front / rear axle
 *   cf, cr          N/rad   < 0                       axle cornering stiffness (F = C·α)
 *   m               kg      > 0                       mass
 *   iz              kg·m²   > 0                       yaw inertia
 *   weight_speeds   m/s     1–8 numbers in [0, 100],  speeds of the weight schedule (optional)
 *                           strictly increasing
 *   q               -       each ≥ 0                  diagonal of Q over [e_d, ė_d, e_φ, ė_φ]:
 *                                                     [4 numbers]; with weight_speeds also
 *                                                     [[4], …] one row per weight speed
 *   r               -       > 0                       R: a number; with weight_speeds also
 *                                                     [r0, r1, …] one per weight speed
 *                   (between weight speeds the generator interpolates q and r linearly in v,
 *                    clamped at the ends)
 *   method          -       "care" | "dare" |         continuous ARE, DARE of the ZOH model,
 *                           "dare-actuator"           DARE of the actuator-augmented model
 *   ts              s       (0, 1]                    DARE sample time / controller period
 *   actuator_delay  s       [0, 0.16]                 EPS transport delay D
 *   actuator_lag    s       [0.005, 2]                EPS first-order time constant τ
 *                           (⌈D/ts⌉ ≤ LAT_MAX_DELAY_STATES for every method)
 *   v_min, v_max    m/s     0 < v_min < v_max ≤ 100   table speed range
 *   grid            -       "auto" | "uniform"        table grid (see tables/README.md)
 *   grid_step       m/s     > 0, divides the range    uniform grid spacing
 *   max_steer       rad     (0, π/2)                  |δ| limit (front-wheel angle)
 *   max_steer_rate  rad/s   > 0                       |δ̇| limit
 *   preview_time    s       [0, 5]                    prediction horizon t_s (0 disables)
 *   theta_ref       -       "seed" | "apollo"         reference heading rule
 *   engage_speed    m/s     [v_min, v_max]            below it the controller holds its output
 *   max_feedback_lat_error  m  > 0, default 0.3       |e_d| fed back (dare-actuator)
 *   min_delay_margin        s  [0, 1], default 0.05   gen warns below it
 *   min_stiffness_factor_range  [lo, hi], 0 < lo ≤ 1 ≤ hi ≤ 10, default [0.7, 1.4]
 *                                                     gen warns when the certificate's range
 *                                                     does not cover it
 *   The app's engage and envelope figures (vehicle_integration_t below), all optional:
 *   engage_blend_time       s      [0, 10],    default 1.0
 *   engage_max_lat_error    m      > 0,        default 1.0
 *   engage_max_heading_error rad   (0, π],     default 0.2
 *   driver_torque_threshold N·m    > 0,        default 1.5
 *   driver_override_time    s      [0, 10],    default 0.1
 *   driver_release_time     s      [0, 10],    default 1.0
 *   actuator_mismatch_tolerance rad > 0,       default 0.05
 *   actuator_mismatch_time  s      (0, 10],    default 0.3
 *   max_lat_accel           m/s²   > 0,        default 3.5886 (3 + 9.81·0.06)
 *   max_lat_jerk            m/s³   > 0,        default 5.0
 *
 * Every value is stored as float32, the precision of the table header: the generator solves
 * with exactly these values (widened to double), so a table's header alone reproduces its gains.
 * Range checks apply to the float32 value.
 */
#ifndef VEHICLE_FILE_H
#define VEHICLE_FILE_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#include "lat_table.h"
#include "lat_types.h"

typedef enum { VEHICLE_GRID_AUTO = 0, VEHICLE_GRID_UNIFORM = 1 } vehicle_grid_t;

/** The app's engage, driver-override, actuator-monitor and envelope figures (plain data). */
typedef struct {
    float engage_blend_time_s;          /**< the error is blended in over this after engaging */
    float engage_max_lat_error_m;       /**< engaging is refused while |e_d| exceeds it */
    float engage_max_heading_error_rad; /**< … or |e_φ| exceeds it */
    float driver_torque_threshold_nm;   /**< driver torque above it counts as overriding */
    float driver_override_time_s;       /**< for this long → override */
    float driver_release_time_s;        /**< torque below the threshold this long → released */
    float actuator_mismatch_tolerance_rad; /**< |measured − predicted| road-wheel angle bound */
    float actuator_mismatch_time_s;     /**< for this long → actuator fault */
    float max_lat_accel_m_s2;           /**< envelope: |vx²·κ|-type lateral acceleration bound */
    float max_lat_jerk_m_s3;            /**< envelope: lateral jerk bound */
} vehicle_integration_t;

/** A parsed, range-checked vehicle file. Plain data, owned by the caller. */
typedef struct {
    lat_vehicle_t vehicle;           /**< geometry, tyres, limits, preview, θ_r rule */
    lat_method_t method;
    float ts_s;
    float actuator_delay_s;          /**< D */
    float actuator_lag_s;            /**< τ */
    /** The weight schedule: n_weights rows (1 without weight_speeds, at speed 0); a single q row
     * or r given for several speeds is repeated into every row. Unused entries are 0. */
    uint32_t n_weights;
    float weight_speeds_m_s[LAT_TABLE_MAX_WEIGHTS];
    float q[LAT_TABLE_MAX_WEIGHTS][LAT_N_STATES];
    float r[LAT_TABLE_MAX_WEIGHTS];
    float v_min_m_s, v_max_m_s;
    vehicle_grid_t grid;
    float grid_step_m_s;             /**< uniform grid only; 0 for auto */
    float min_delay_margin_s;        /**< gen warns when a row's delay margin is below */
    float min_stiffness_factor_low;  /**< gen warns when a row's stiffness range is inside */
    float min_stiffness_factor_high; /**<   [low, high] (it should cover it) */
    vehicle_integration_t integration;
} vehicle_file_t;

/**
 * Parse `len` bytes of vehicle-file text. `name` (e.g. the path) prefixes error messages.
 * On success fills `out` and returns true. On failure returns false, leaves `out` zeroed and
 * writes one line (no newline) into `err` naming the key and line, e.g.
 * "sedan.toml:4: key 'cf': must be < 0 (got 110000)" or "sedan.toml: missing key 'iz'".
 * `err` may be NULL when err_len = 0. Cost O(len); no allocation.
 */
bool vehicle_file_parse(const char *text, size_t len, const char *name, vehicle_file_t *out,
                        char *err, size_t err_len);

/**
 * True when table `t` was solved for this file: a, b, cf, cr, m, iz, ts, method, v_min, v_max,
 * actuator_delay, actuator_lag and the weight schedule (n_weights, weight_speeds, q, r) all
 * equal bit for bit (both are float32). Otherwise false, and `why` names the first field that
 * differs with both values, e.g. "cf: table -110000, vehicle file -100000".
 */
bool vehicle_file_matches_table(const vehicle_file_t *vf, const lat_table_t *t, char *why,
                                size_t why_len);

#endif /* VEHICLE_FILE_H */
