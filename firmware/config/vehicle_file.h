/*
 * vehicle_file.h — the vehicle file (tables/NAME.toml): a strict, small TOML subset.
 *
 * Grammar, one item per line:
 *   key = number            e.g.  cf = -110000     (decimal, optional sign/fraction/exponent)
 *   key = "string"          e.g.  method = "care"  (no escapes)
 *   key = [n, n, n, n]      e.g.  q = [1, 1, 1, 1] (exactly four numbers, one line)
 *   # comment               (also after a value); blank lines
 * No tables ([section]), no multi-line values, no duplicate keys. Every key below is required
 * except grid_step, which is required with grid = "uniform" and refused with grid = "auto".
 *
 *   key             unit    range                     meaning
 *   a, b            m       > 0                       CoG to front / rear axle
 *   cf, cr          N/rad   < 0                       axle cornering stiffness (F = C·α)
 *   m               kg      > 0                       mass
 *   iz              kg·m²   > 0                       yaw inertia
 *   q               -       each ≥ 0                  diagonal of the LQR state weight Q
 *   r               -       > 0                       LQR input weight R
 *   method          -       "care" | "dare"           continuous ARE, or DARE of the ZOH model
 *   ts              s       (0, 1]                    DARE sample time / controller period
 *   v_min, v_max    m/s     0 < v_min < v_max ≤ 100   table speed range
 *   grid            -       "auto" | "uniform"        table grid (see tables/README.md)
 *   grid_step       m/s     > 0, divides the range    uniform grid spacing
 *   max_steer       rad     (0, π/2)                  |δ| limit (front-wheel angle)
 *   max_steer_rate  rad/s   > 0                       |δ̇| limit
 *   preview_time    s       [0, 5]                    prediction horizon t_s (0 disables)
 *   theta_ref       -       "seed" | "apollo"         reference heading rule
 *   engage_speed    m/s     [v_min, v_max]            below it the controller holds its output
 *
 * Every value is stored as float32, the precision of the table header: the generator solves
 * with exactly these values (widened to double), so a table's header alone reproduces its gains.
 * Range checks apply to the float32 value.
 */
#ifndef VEHICLE_FILE_H
#define VEHICLE_FILE_H

#include <stdbool.h>
#include <stddef.h>

#include "lat_table.h"
#include "lat_types.h"

typedef enum { VEHICLE_GRID_AUTO = 0, VEHICLE_GRID_UNIFORM = 1 } vehicle_grid_t;

/** A parsed, range-checked vehicle file. Plain data, owned by the caller. */
typedef struct {
    lat_vehicle_t vehicle;           /**< geometry, tyres, limits, preview, θ_r rule */
    float q[LAT_N_STATES];           /**< diagonal of Q */
    float r;                         /**< R */
    lat_method_t method;
    float ts_s;
    float v_min_m_s, v_max_m_s;
    vehicle_grid_t grid;
    float grid_step_m_s;             /**< uniform grid only; 0 for auto */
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
 * Read the file at `path` (at most 64 KiB) and parse it as vehicle_file_parse does; I/O errors
 * are reported the same way ("PATH: cannot open: No such file or directory").
 */
bool vehicle_file_load(const char *path, vehicle_file_t *out, char *err, size_t err_len);

/**
 * True when table `t` was solved for this file: a, b, cf, cr, m, iz, q, r, ts, method, v_min
 * and v_max all equal bit for bit (both are float32). Otherwise false, and `why` names the
 * first field that differs with both values, e.g. "cf: table -110000, vehicle file -100000".
 */
bool vehicle_file_matches_table(const vehicle_file_t *vf, const lat_table_t *t, char *why,
                                size_t why_len);

#endif /* VEHICLE_FILE_H */
