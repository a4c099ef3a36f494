/*
 * lat_table.h — the gain table: format, validation and O(1) lookup of K(vx).
 *
 * File format v2 (little-endian, every field naturally aligned; see tables/README.md):
 *   offset  size  field
 *   0       4     magic "LQRK"
 *   4       2     version = 2
 *   6       2     header_bytes = 404 (rows start here)
 *   8       4     total_bytes = 404 + n_rows·(4·n_gains + 16) + 4
 *   12      4     n_rows
 *   16      1     method: 0 CARE (lqr), 1 DARE (dlqr of the ZOH model), 2 DARE-ACTUATOR (the
 *                 ZOH model augmented with the actuator lag and the command delay chain)
 *   17      1     n_segments (1..8)
 *   18      1     n_gains: 4 for CARE/DARE; 5 + n_delay for DARE-ACTUATOR
 *   19      1     n_delay: 0 for CARE/DARE; 1..LAT_MAX_DELAY_STATES for DARE-ACTUATOR
 *   20      24    a, b, cf, cr, m, iz (float32, SI)
 *   44      4     ts (float32, s: the DARE sample time and the controller period)
 *   48      8     v_min, v_max (float32, m/s)
 *   56      8     actuator_delay D (s, ≥ 0), actuator_lag τ (s, > 0) (float32)
 *   64      12    act_phi = e^{−ts/τ}, act_g0 = 1 − e^{−(ts−θ)/τ},
 *                 act_g1 = e^{−(ts−θ)/τ}·(1 − e^{−θ/τ}) (float32), where D = act_m·ts + θ
 *   76      4     act_m (uint32, ≤ LAT_MAX_DELAY_STATES): whole periods of delay
 *                 The road-wheel angle model: δ[k+1] = φ·δ[k] + g0·u[k−m] + g1·u[k−m−1].
 *   80      4     n_weights (uint32, 1..8)
 *   84      32    weight_speeds[8] (float32, m/s, strictly increasing)
 *   116     128   q[8][4] (float32, ≥ 0: Q = diag(q) over e = [e_d, ė_d, e_φ, ė_φ])
 *   244     32    r[8] (float32, > 0)
 *                 The weights the gains were solved with: linear in v between weight speeds,
 *                 clamped at the ends; unused weight slots are all zero.
 *   276     128   8 segments {float32 v0, float32 dv, uint32 n_points, uint32 first_row};
 *                 unused segments are all zero. Segment i+1 starts where segment i ends.
 *   404     4·n_gains·n_rows  rows: k_1..k_{n_gains} float32, row j = K at its grid speed
 *   …       16·n_rows  certificate: {spectral_radius, delay_margin_s, stiffness_factor_low,
 *                 stiffness_factor_high} float32 per row, at that row's grid speed
 *   end−4   4     CRC-32 (IEEE 802.3, as zlib.crc32) of every byte before it
 *
 * Gain order: CARE/DARE K = [k_e_d, k_ė_d, k_e_φ, k_ė_φ] (δ = −K·e + δ_f). DARE-ACTUATOR
 * K = [the same four, k_δ, k_c0 … k_c{n_delay−1}] on x = [e, δ̂, u[k−1] … u[k−n_delay]], and
 * the input is the command increment: u[k] = u[k−1] − K·x.
 *
 * Exactly (lat_table_open rejects anything else with LAT_TABLE_ERR_LAYOUT): rows are
 * contiguous and not shared: first_row[0] = 0, first_row[i+1] = first_row[i] + n_points[i],
 * Σ n_points = n_rows (so a boundary speed is stored twice, as the last row of segment i and the
 * first of i+1); speeds are contiguous: v0[i+1] = v0[i] + dv[i]·(n_points[i] − 1), dv > 0,
 * v_min = v0[0], v_max = the last segment's end (float32 slack 1e-5 relative, 1e-5 m/s below
 * 1 m/s); method ≤ 2 and
 * n_gains/n_delay as above; for DARE-ACTUATOR act_m ≤ n_delay, and act_m + 1 ≤ n_delay when
 * act_g1 ≠ 0; act_m·ts ≤ D ≤ (act_m + 1)·ts (slack 1e-5·ts); φ ∈ (0, 1), g0 ∈ (0, 1],
 * g1 ∈ [0, 1), |φ + g0 + g1 − 1| ≤ 1e-5 (unit DC gain); the weights as above; every gain
 * finite; every certificate row finite with 0 ≤ spectral_radius < 1 (the generator refuses an
 * unstable design), delay_margin_s ≥ 0, 0 < stiffness_factor_low ≤ 1 ≤ stiffness_factor_high.
 */
#ifndef LAT_TABLE_H
#define LAT_TABLE_H

#include "lat_types.h"

#define LAT_TABLE_MAGIC "LQRK"
#define LAT_TABLE_VERSION 2u
#define LAT_TABLE_HEADER_BYTES 404u
#define LAT_TABLE_MAX_SEGMENTS 8u
#define LAT_TABLE_MAX_WEIGHTS 8u
/** Bytes of the certificate per row (four float32). */
#define LAT_TABLE_CERT_BYTES 16u

typedef enum {
    LAT_METHOD_CARE = 0,
    LAT_METHOD_DARE = 1,
    LAT_METHOD_DARE_ACTUATOR = 2,
} lat_method_t;

typedef struct {
    float v0_m_s;
    float dv_m_s;
    uint32_t n_points; /**< ≥ 2 */
    uint32_t first_row;
} lat_table_segment_t;

/** The stability certificate of one grid row (computed by the generator, see tables/README.md). */
typedef struct {
    float spectral_radius;       /**< of the nominal closed loop, in [0, 1) */
    float delay_margin_s;        /**< extra transport delay before ρ ≥ 1 (capped, see README) */
    float stiffness_factor_low;  /**< common factor on cf and cr: stable down to this, ≤ 1 */
    float stiffness_factor_high; /**< … and up to this, ≥ 1 */
} lat_table_certificate_t;

/** The parameters a table was solved for (compared with the vehicle file before use). */
typedef struct {
    float a_m, b_m, cf_n_rad, cr_n_rad, m_kg, iz_kg_m2;
    float ts_s;
    lat_method_t method;
    float actuator_delay_s, actuator_lag_s;
    uint32_t n_weights;                                   /**< 1..LAT_TABLE_MAX_WEIGHTS */
    float weight_speeds_m_s[LAT_TABLE_MAX_WEIGHTS];       /**< unused entries 0 */
    float q[LAT_TABLE_MAX_WEIGHTS][LAT_N_STATES];
    float r[LAT_TABLE_MAX_WEIGHTS];
} lat_table_params_t;

/** A validated, read-only view of a table held in the caller's (flash) memory. */
typedef struct {
    const uint8_t *bytes;     /**< the whole image, not copied */
    const float *rows;        /**< n_rows × n_gains gains, points into bytes */
    const lat_table_certificate_t *certificate; /**< n_rows entries, points into bytes */
    uint32_t n_rows;
    uint32_t n_gains;         /**< 4, or 5 + n_delay (≤ LAT_MAX_GAINS) */
    uint32_t n_delay;         /**< command-history states of the gains (0 for CARE/DARE) */
    uint32_t n_segments;
    lat_table_segment_t segments[LAT_TABLE_MAX_SEGMENTS];
    float v_min_m_s, v_max_m_s;
    /* The actuator model δ[k+1] = act_phi·δ[k] + act_g0·u[k−act_m] + act_g1·u[k−act_m−1]
     * (u[k−0] is this cycle's command), exact for the lag and the delay at period ts. */
    float act_phi, act_g0, act_g1;
    uint32_t act_m;
    lat_table_params_t params;
} lat_table_t;

typedef enum {
    LAT_TABLE_OK = 0,
    LAT_TABLE_ERR_SIZE,     /**< shorter than a header, or total_bytes ≠ the length given */
    LAT_TABLE_ERR_MAGIC,
    LAT_TABLE_ERR_VERSION,
    LAT_TABLE_ERR_CRC,
    LAT_TABLE_ERR_LAYOUT,   /**< any inconsistency listed above */
} lat_table_status_t;

/**
 * Validate `len` bytes at `bytes` and fill `out` with a view into them (no copy: `bytes` must
 * outlive `out`). `bytes` must be 4-byte aligned. Cost O(len) (the CRC). On any error `out` is
 * left unusable (n_rows = 0) and the status names the first check that failed, in this order:
 * SIZE (NULL or len < 408), MAGIC, VERSION, SIZE (total_bytes ≠ len), CRC, LAYOUT (including a
 * misaligned `bytes`). Rows and certificate are read in place as float32, so the host must be
 * little-endian.
 */
lat_table_status_t lat_table_open(lat_table_t *out, const void *bytes, size_t len);

/** A short constant English name of a status, for logs. */
const char *lat_table_status_name(lat_table_status_t status);

/** A short constant name of a method ("care", "dare", "dare-actuator"; "?" otherwise). */
const char *lat_table_method_name(lat_method_t method);

/**
 * K at speed vx: fills k_out[0 .. n_gains−1] (the rest of k_out is left alone). O(1) (at most
 * n_segments compares, one division), linear interpolation between grid speeds, clamped to
 * [v_min, v_max] at the ends (a NaN vx reads the v_min gains). `t` must come from a successful
 * lat_table_open. At a segment boundary both segments give the same speed; the upper segment's
 * first row is used.
 */
void lat_table_gain_at(const lat_table_t *t, float vx_m_s, float k_out[LAT_MAX_GAINS]);

#endif /* LAT_TABLE_H */
