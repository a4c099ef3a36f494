/* lat_table.c — gain table validation and K(vx) lookup (format in lat_table.h). */
#include "lat_table.h"

#include <math.h>
#include <string.h>

#include "lat_crc32.h"
#include "lat_finite.h"

enum {
    OFF_MAGIC = 0,
    OFF_VERSION = 4,
    OFF_HEADER_BYTES = 6,
    OFF_TOTAL_BYTES = 8,
    OFF_N_ROWS = 12,
    OFF_METHOD = 16,
    OFF_N_SEGMENTS = 17,
    OFF_N_GAINS = 18,
    OFF_N_DELAY = 19,
    OFF_PARAMS = 20,    /* a, b, cf, cr, m, iz */
    OFF_TS = 44,
    OFF_V_MIN = 48,
    OFF_V_MAX = 52,
    OFF_ACT_DELAY = 56,
    OFF_ACT_LAG = 60,
    OFF_ACT_PHI = 64,
    OFF_ACT_G0 = 68,
    OFF_ACT_G1 = 72,
    OFF_ACT_M = 76,
    OFF_N_WEIGHTS = 80,
    OFF_WEIGHT_SPEEDS = 84,
    OFF_Q = 116,
    OFF_R = 244,
    OFF_SEGMENTS = 276,
    SEGMENT_BYTES = 16,
    CRC_BYTES = 4,
};

/* Two grid speeds that should coincide (a segment's end and the next one's start, v_min and the
 * first speed) are compared with this relative slack: the generator computes the grid in double
 * and stores float32, and v0 + dv·(n − 1) redone in float32 differs by a few ulps. */
#define GRID_REL_TOL 1e-5f
/* Slack of the actuator checks: the coefficients are float32 roundings of double values. */
#define ACT_TOL 1e-5f

static uint32_t read_u16(const uint8_t *p) { return (uint32_t)p[0] | (uint32_t)p[1] << 8; }

static uint32_t read_u32(const uint8_t *p)
{
    return (uint32_t)p[0] | (uint32_t)p[1] << 8 | (uint32_t)p[2] << 16 | (uint32_t)p[3] << 24;
}

static float read_f32(const uint8_t *p)
{
    const uint32_t bits = read_u32(p);
    float f;
    (void)memcpy(&f, &bits, sizeof f);
    return f;
}

static bool all_zero(const uint8_t *p, size_t n)
{
    for (size_t i = 0; i < n; i++) {
        if (p[i] != 0u) {
            return false;
        }
    }
    return true;
}

static bool grid_speeds_equal(float a, float b)
{
    return fabsf(a - b) <= GRID_REL_TOL * fmaxf(1.0f, fabsf(b));
}

static float segment_end(const lat_table_segment_t *s)
{
    const uint32_t steps = s->n_points - 1u;
    return s->v0_m_s + s->dv_m_s * (float)steps;
}

static bool segments_valid(lat_table_t *t, const uint8_t *raw)
{
    uint32_t next_row = 0;
    for (uint32_t i = 0; i < LAT_TABLE_MAX_SEGMENTS; i++) {
        const uint8_t *p = &raw[(size_t)OFF_SEGMENTS + (size_t)i * SEGMENT_BYTES];
        const lat_table_segment_t s = {
            .v0_m_s = read_f32(p), .dv_m_s = read_f32(&p[4]),
            .n_points = read_u32(&p[8]), .first_row = read_u32(&p[12]),
        };
        if (i >= t->n_segments) {
            /* unused segments are all zero bytes: a stray value means a writer disagrees */
            if (!all_zero(p, SEGMENT_BYTES)) {
                return false;
            }
            continue;
        }
        if (!isfinite(s.v0_m_s) || !isfinite(s.dv_m_s) || !(s.dv_m_s > 0.0f) || s.n_points < 2u ||
            s.first_row != next_row || s.n_points > t->n_rows - next_row) {
            return false;
        }
        if (i > 0u && !grid_speeds_equal(segment_end(&t->segments[i - 1u]), s.v0_m_s)) {
            return false;
        }
        next_row += s.n_points;
        t->segments[i] = s;
    }
    const lat_table_segment_t *last = &t->segments[t->n_segments - 1u];
    return next_row == t->n_rows && t->v_min_m_s < t->v_max_m_s &&
           grid_speeds_equal(t->segments[0].v0_m_s, t->v_min_m_s) &&
           grid_speeds_equal(segment_end(last), t->v_max_m_s);
}

static bool certificate_valid(const lat_table_certificate_t *c, uint32_t n_rows)
{
    for (uint32_t i = 0; i < n_rows; i++) {
        const lat_table_certificate_t r = c[i];
        const float all[] = { r.spectral_radius, r.delay_margin_s, r.stiffness_factor_low,
                              r.stiffness_factor_high };
        if (!lat_all_finite(all, sizeof all / sizeof all[0]) ||
            !(r.spectral_radius >= 0.0f && r.spectral_radius < 1.0f) ||
            !(r.delay_margin_s >= 0.0f) || !(r.stiffness_factor_low > 0.0f) ||
            !(r.stiffness_factor_low <= 1.0f) || !(r.stiffness_factor_high >= 1.0f)) {
            return false;
        }
    }
    return true;
}

static void read_params(lat_table_params_t *pp, const uint8_t *raw)
{
    const uint8_t *p = &raw[OFF_PARAMS];
    pp->a_m = read_f32(p);
    pp->b_m = read_f32(&p[4]);
    pp->cf_n_rad = read_f32(&p[8]);
    pp->cr_n_rad = read_f32(&p[12]);
    pp->m_kg = read_f32(&p[16]);
    pp->iz_kg_m2 = read_f32(&p[20]);
    pp->ts_s = read_f32(&raw[OFF_TS]);
    /* actuator_valid has refused any other byte than 0, 1, 2 */
    if (raw[OFF_METHOD] == 0u) {
        pp->method = LAT_METHOD_CARE;
    } else if (raw[OFF_METHOD] == 1u) {
        pp->method = LAT_METHOD_DARE;
    } else {
        pp->method = LAT_METHOD_DARE_ACTUATOR;
    }
    pp->actuator_delay_s = read_f32(&raw[OFF_ACT_DELAY]);
    pp->actuator_lag_s = read_f32(&raw[OFF_ACT_LAG]);
    pp->n_weights = read_u32(&raw[OFF_N_WEIGHTS]);
    for (uint32_t w = 0; w < LAT_TABLE_MAX_WEIGHTS; w++) {
        pp->weight_speeds_m_s[w] = read_f32(&raw[(size_t)OFF_WEIGHT_SPEEDS + (size_t)4u * w]);
        for (uint32_t i = 0; i < (uint32_t)LAT_N_STATES; i++) {
            const size_t q_index = (size_t)LAT_N_STATES * w + i;
            pp->q[w][i] = read_f32(&raw[(size_t)OFF_Q + (size_t)4u * q_index]);
        }
        pp->r[w] = read_f32(&raw[(size_t)OFF_R + (size_t)4u * w]);
    }
}

/* n_weights in 1..8, speeds strictly increasing, q ≥ 0 and r > 0 finite, unused slots zero. */
static bool weights_valid(const lat_table_params_t *p, const uint8_t *raw)
{
    if (p->n_weights < 1u || p->n_weights > LAT_TABLE_MAX_WEIGHTS) {
        return false;
    }
    for (uint32_t w = 0; w < p->n_weights; w++) {
        if (!isfinite(p->weight_speeds_m_s[w]) || !lat_all_finite(p->q[w], LAT_N_STATES) ||
            !isfinite(p->r[w]) || !(p->r[w] > 0.0f) ||
            (w > 0u && !(p->weight_speeds_m_s[w] > p->weight_speeds_m_s[w - 1u]))) {
            return false;
        }
        for (uint32_t i = 0; i < LAT_N_STATES; i++) {
            if (!(p->q[w][i] >= 0.0f)) {
                return false;
            }
        }
    }
    const uint32_t unused = LAT_TABLE_MAX_WEIGHTS - p->n_weights;
    const size_t used = p->n_weights;
    return all_zero(&raw[(size_t)OFF_WEIGHT_SPEEDS + 4u * used], (size_t)4u * unused) &&
           all_zero(&raw[(size_t)OFF_Q + 16u * used], (size_t)16u * unused) &&
           all_zero(&raw[(size_t)OFF_R + 4u * used], (size_t)4u * unused);
}

/* The gain count matches the method, and the actuator model is one a lag and a delay give. */
static bool actuator_valid(const lat_table_t *t, const uint8_t *raw)
{
    const uint32_t method = raw[OFF_METHOD];
    const float ts = read_f32(&raw[OFF_TS]);
    const float d = read_f32(&raw[OFF_ACT_DELAY]);
    const float lag = read_f32(&raw[OFF_ACT_LAG]);
    const float head[] = { ts, d, lag, t->act_phi, t->act_g0, t->act_g1 };
    if (method > 2u || !lat_all_finite(head, sizeof head / sizeof head[0]) || !(ts > 0.0f) ||
        !(d >= 0.0f) || !(lag > 0.0f) || t->act_m > (uint32_t)LAT_MAX_DELAY_STATES) {
        return false;
    }
    const bool gains_ok = method == 2u
        ? t->n_delay >= 1u && t->n_delay <= (uint32_t)LAT_MAX_DELAY_STATES &&
              t->n_gains == 5u + t->n_delay && t->act_m <= t->n_delay &&
              (!(t->act_g1 > 0.0f) || t->act_m + 1u <= t->n_delay)
        : t->n_delay == 0u && t->n_gains == (uint32_t)LAT_N_STATES;
    const float m = (float)t->act_m;
    return gains_ok && m * ts <= d + ACT_TOL * ts && d <= (m + 1.0f) * ts * (1.0f + ACT_TOL) &&
           t->act_phi > 0.0f && t->act_phi < 1.0f && t->act_g0 > 0.0f && t->act_g0 <= 1.0f &&
           t->act_g1 >= 0.0f && t->act_g1 < 1.0f &&
           fabsf(t->act_phi + t->act_g0 + t->act_g1 - 1.0f) <= ACT_TOL;
}

static lat_table_status_t check_layout(lat_table_t *t, const uint8_t *raw)
{
    const uint64_t row_bytes = 4u * (uint64_t)t->n_gains + LAT_TABLE_CERT_BYTES;
    const uint64_t expected_total =
        (uint64_t)LAT_TABLE_HEADER_BYTES + (uint64_t)t->n_rows * row_bytes + CRC_BYTES;
    if (read_u16(&raw[OFF_HEADER_BYTES]) != LAT_TABLE_HEADER_BYTES ||
        read_u32(&raw[OFF_TOTAL_BYTES]) != expected_total || t->n_segments < 1u ||
        t->n_segments > LAT_TABLE_MAX_SEGMENTS || !isfinite(t->v_min_m_s) ||
        !isfinite(t->v_max_m_s) || !actuator_valid(t, raw)) {
        return LAT_TABLE_ERR_LAYOUT;
    }
    read_params(&t->params, raw);
    if (!weights_valid(&t->params, raw) || !segments_valid(t, raw) ||
        !lat_all_finite(t->rows, (size_t)t->n_rows * t->n_gains) ||
        !certificate_valid(t->certificate, t->n_rows)) {
        return LAT_TABLE_ERR_LAYOUT;
    }
    return LAT_TABLE_OK;
}

lat_table_status_t lat_table_open(lat_table_t *out, const void *bytes, size_t len)
{
    (void)memset(out, 0, sizeof *out);
    const uint8_t *raw = bytes;
    if (bytes == NULL || len < (size_t)LAT_TABLE_HEADER_BYTES + CRC_BYTES) {
        return LAT_TABLE_ERR_SIZE;
    }
    if (memcmp(&raw[OFF_MAGIC], LAT_TABLE_MAGIC, 4) != 0) {
        return LAT_TABLE_ERR_MAGIC;
    }
    if (read_u16(&raw[OFF_VERSION]) != LAT_TABLE_VERSION) {
        return LAT_TABLE_ERR_VERSION;
    }
    if (read_u32(&raw[OFF_TOTAL_BYTES]) != len) {
        return LAT_TABLE_ERR_SIZE;
    }
    if (lat_crc32_update(0, raw, len - CRC_BYTES) != read_u32(&raw[len - CRC_BYTES])) {
        return LAT_TABLE_ERR_CRC;
    }
    /* rows are read in place as float32: the image must be aligned (little-endian host) */
    if (((uintptr_t)raw & 3u) != 0u) {
        return LAT_TABLE_ERR_LAYOUT;
    }
    const uint32_t n_rows = read_u32(&raw[OFF_N_ROWS]);
    const uint32_t n_gains = raw[OFF_N_GAINS];
    lat_table_t t = {
        .bytes = raw,
        .rows = (const float *)(const void *)&raw[LAT_TABLE_HEADER_BYTES],
        .n_rows = n_rows,
        .n_gains = n_gains,
        .n_delay = raw[OFF_N_DELAY],
        .n_segments = raw[OFF_N_SEGMENTS],
        .v_min_m_s = read_f32(&raw[OFF_V_MIN]),
        .v_max_m_s = read_f32(&raw[OFF_V_MAX]),
        .act_phi = read_f32(&raw[OFF_ACT_PHI]),
        .act_g0 = read_f32(&raw[OFF_ACT_G0]),
        .act_g1 = read_f32(&raw[OFF_ACT_G1]),
        .act_m = read_u32(&raw[OFF_ACT_M]),
    };
    /* the certificate follows the rows; only dereferenced once total_bytes has been checked */
    const uint64_t cert_offset = (uint64_t)LAT_TABLE_HEADER_BYTES + 4u * (uint64_t)n_rows * n_gains;
    if (cert_offset > len) {
        return LAT_TABLE_ERR_LAYOUT;
    }
    t.certificate = (const lat_table_certificate_t *)(const void *)&raw[cert_offset];
    const lat_table_status_t st = check_layout(&t, raw);
    if (st != LAT_TABLE_OK) {
        return st;
    }
    *out = t;
    return LAT_TABLE_OK;
}

const char *lat_table_status_name(lat_table_status_t status)
{
    switch (status) {
    case LAT_TABLE_OK: return "ok";
    case LAT_TABLE_ERR_SIZE: return "bad size";
    case LAT_TABLE_ERR_MAGIC: return "bad magic";
    case LAT_TABLE_ERR_VERSION: return "unsupported version";
    case LAT_TABLE_ERR_CRC: return "CRC mismatch";
    case LAT_TABLE_ERR_LAYOUT: return "inconsistent layout";
    default: return "unknown status"; /* a value outside the enum */
    }
}

const char *lat_table_method_name(lat_method_t method)
{
    switch (method) {
    case LAT_METHOD_CARE: return "care";
    case LAT_METHOD_DARE: return "dare";
    case LAT_METHOD_DARE_ACTUATOR: return "dare-actuator";
    default: return "?"; /* a value outside the enum */
    }
}

void lat_table_gain_at(const lat_table_t *t, float vx_m_s, float k_out[LAT_MAX_GAINS])
{
    /* fmaxf/fminf return the other operand for NaN: a NaN speed reads the v_min gains */
    const float v = fminf(fmaxf(vx_m_s, t->v_min_m_s), t->v_max_m_s);
    uint32_t seg = t->n_segments - 1u;
    while (seg > 0u && v < t->segments[seg].v0_m_s) {
        seg--;
    }
    const lat_table_segment_t *s = &t->segments[seg];
    const float u = fmaxf((v - s->v0_m_s) / s->dv_m_s, 0.0f);
    const uint32_t last_cell = s->n_points - 2u;
    const uint32_t cell = u >= (float)last_cell ? last_cell : (uint32_t)u;
    const float frac = fminf(u - (float)cell, 1.0f);
    const float *lo = &t->rows[(size_t)(s->first_row + cell) * t->n_gains];
    const float *hi = &lo[t->n_gains];
    for (uint32_t i = 0; i < t->n_gains; i++) {
        k_out[i] = lo[i] + frac * (hi[i] - lo[i]);
    }
}
