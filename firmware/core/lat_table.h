/*
 * lat_table.h — the gain table: format, validation and O(1) lookup of K(vx).
 *
 * File format v1 (little-endian, every field naturally aligned; see tables/README.md):
 *   offset  size  field
 *   0       4     magic "LQRK"
 *   4       2     version = 1
 *   6       2     header_bytes = 204 (rows start here)
 *   8       4     total_bytes (header + rows + 4-byte CRC)
 *   12      4     n_rows
 *   16      1     method: 0 = CARE (lqr), 1 = DARE (dlqr of the ZOH-discretised model)
 *   17      1     n_segments (1..8)
 *   18      2     reserved, 0
 *   20      24    a, b, cf, cr, m, iz (float32, SI)
 *   44      16    q[4] (float32, diagonal of Q)
 *   60      4     r (float32)
 *   64      4     ts (float32, s: the DARE sample time; the controller period for CARE)
 *   68      4     v_min, 72 4 v_max (float32, m/s)
 *   76      128   8 segments {float32 v0, float32 dv, uint32 n_points, uint32 first_row};
 *                 unused segments are all zero. Segment i+1 starts where segment i ends.
 *                 Exactly (lat_table_open rejects anything else with LAT_TABLE_ERR_LAYOUT):
 *                 rows are contiguous and not shared: first_row[0] = 0, first_row[i+1] =
 *                 first_row[i] + n_points[i], Σ n_points = n_rows (so a boundary speed is stored
 *                 twice, as the last row of segment i and the first of i+1); speeds are
 *                 contiguous: v0[i+1] = v0[i] + dv[i]·(n_points[i] − 1), dv > 0, v_min = v0[0],
 *                 v_max = the last segment's end (float32 slack 1e-5 relative); reserved = 0;
 *                 method ∈ {0, 1}; every gain finite.
 *   204     16·n  rows: k1..k4 float32, row j = K at its grid speed
 *   end−4   4     CRC-32 (IEEE 802.3, as zlib.crc32) of every byte before it
 */
#ifndef LAT_TABLE_H
#define LAT_TABLE_H

#include "lat_types.h"

#define LAT_TABLE_MAGIC "LQRK"
#define LAT_TABLE_VERSION 1u
#define LAT_TABLE_HEADER_BYTES 204u
#define LAT_TABLE_MAX_SEGMENTS 8u

typedef enum { LAT_METHOD_CARE = 0, LAT_METHOD_DARE = 1 } lat_method_t;

typedef struct {
    float v0_m_s;
    float dv_m_s;
    uint32_t n_points; /**< ≥ 2 */
    uint32_t first_row;
} lat_table_segment_t;

/** The parameters a table was solved for (compared with the vehicle file before use). */
typedef struct {
    float a_m, b_m, cf_n_rad, cr_n_rad, m_kg, iz_kg_m2;
    float q[LAT_N_STATES];
    float r;
    float ts_s;
    lat_method_t method;
} lat_table_params_t;

/** A validated, read-only view of a table held in the caller's (flash) memory. */
typedef struct {
    const uint8_t *bytes;     /**< the whole image, not copied */
    const float *rows;        /**< n_rows × 4 gains, points into bytes */
    uint32_t n_rows;
    uint32_t n_segments;
    lat_table_segment_t segments[LAT_TABLE_MAX_SEGMENTS];
    float v_min_m_s, v_max_m_s;
    lat_table_params_t params;
} lat_table_t;

typedef enum {
    LAT_TABLE_OK = 0,
    LAT_TABLE_ERR_SIZE,     /**< shorter than a header, or total_bytes ≠ the length given */
    LAT_TABLE_ERR_MAGIC,
    LAT_TABLE_ERR_VERSION,
    LAT_TABLE_ERR_CRC,
    LAT_TABLE_ERR_LAYOUT,   /**< segments/rows inconsistent, grid not increasing, gains not finite */
} lat_table_status_t;

/**
 * Validate `len` bytes at `bytes` and fill `out` with a view into them (no copy: `bytes` must
 * outlive `out`). `bytes` must be 4-byte aligned. Cost O(len) (the CRC). On any error `out` is
 * left unusable (n_rows = 0) and the status names the first check that failed, in this order:
 * SIZE (NULL or len < 208), MAGIC, VERSION, SIZE (total_bytes ≠ len), CRC, LAYOUT (including a
 * misaligned `bytes`). The rows are read in place as float32, so the host must be little-endian.
 */
lat_table_status_t lat_table_open(lat_table_t *out, const void *bytes, size_t len);

/** A short constant English name of a status, for logs. */
const char *lat_table_status_name(lat_table_status_t status);

/**
 * K at speed vx: O(1) (at most n_segments compares, one division), linear interpolation between
 * grid speeds, clamped to [v_min, v_max] at the ends (a NaN vx reads the v_min gains). `t` must
 * come from a successful lat_table_open. At a segment boundary both segments give the same
 * speed; the upper segment's first row is used.
 */
void lat_table_gain_at(const lat_table_t *t, float vx_m_s, float k_out[LAT_N_STATES]);

#endif /* LAT_TABLE_H */
