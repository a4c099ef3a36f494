/* lat_table.c — gain table validation and K(vx) lookup (format in lat_table.h). */
#include "lat_table.h"

#include <math.h>
#include <string.h>

#include "lat_crc32.h"

enum {
    OFF_MAGIC = 0,
    OFF_VERSION = 4,
    OFF_HEADER_BYTES = 6,
    OFF_TOTAL_BYTES = 8,
    OFF_N_ROWS = 12,
    OFF_METHOD = 16,
    OFF_N_SEGMENTS = 17,
    OFF_RESERVED = 18,
    OFF_PARAMS = 20,    /* a, b, cf, cr, m, iz */
    OFF_Q = 44,
    OFF_R = 60,
    OFF_TS = 64,
    OFF_V_MIN = 68,
    OFF_V_MAX = 72,
    OFF_SEGMENTS = 76,
    SEGMENT_BYTES = 16,
    ROW_BYTES = 16,
    CRC_BYTES = 4,
};

/* Two grid speeds that should coincide (a segment's end and the next one's start, v_min and the
 * first speed) are compared with this relative slack: the generator computes the grid in double
 * and stores float32, and v0 + dv·(n − 1) redone in float32 differs by a few ulps. */
#define GRID_REL_TOL 1e-5f

static uint32_t read_u16(const uint8_t *p) { return (uint32_t)p[0] | (uint32_t)p[1] << 8; }

static uint32_t read_u32(const uint8_t *p)
{
    return (uint32_t)p[0] | (uint32_t)p[1] << 8 | (uint32_t)p[2] << 16 | (uint32_t)p[3] << 24;
}

static float read_f32(const uint8_t *p)
{
    const uint32_t bits = read_u32(p);
    float f;
    memcpy(&f, &bits, sizeof f);
    return f;
}

static bool grid_speeds_equal(float a, float b)
{
    return fabsf(a - b) <= GRID_REL_TOL * fmaxf(1.0f, fabsf(b));
}

static float segment_end(const lat_table_segment_t *s)
{
    return s->v0_m_s + s->dv_m_s * (float)(s->n_points - 1u);
}

static bool segments_valid(lat_table_t *t, const uint8_t *raw)
{
    uint32_t next_row = 0;
    for (uint32_t i = 0; i < LAT_TABLE_MAX_SEGMENTS; i++) {
        const uint8_t *p = raw + OFF_SEGMENTS + i * SEGMENT_BYTES;
        const lat_table_segment_t s = {
            .v0_m_s = read_f32(p), .dv_m_s = read_f32(p + 4),
            .n_points = read_u32(p + 8), .first_row = read_u32(p + 12),
        };
        if (i >= t->n_segments) {
            /* unused segments are all zero bytes: a stray value means a writer disagrees */
            static const uint8_t zero[SEGMENT_BYTES];
            if (memcmp(p, zero, SEGMENT_BYTES) != 0) {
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

static bool gains_finite(const float *rows, uint32_t n_rows)
{
    for (uint32_t i = 0; i < n_rows * LAT_N_STATES; i++) {
        if (!isfinite(rows[i])) {
            return false;
        }
    }
    return true;
}

static void read_params(lat_table_params_t *pp, const uint8_t *raw)
{
    const uint8_t *p = raw + OFF_PARAMS;
    pp->a_m = read_f32(p);
    pp->b_m = read_f32(p + 4);
    pp->cf_n_rad = read_f32(p + 8);
    pp->cr_n_rad = read_f32(p + 12);
    pp->m_kg = read_f32(p + 16);
    pp->iz_kg_m2 = read_f32(p + 20);
    for (uint32_t i = 0; i < LAT_N_STATES; i++) {
        pp->q[i] = read_f32(raw + OFF_Q + 4u * i);
    }
    pp->r = read_f32(raw + OFF_R);
    pp->ts_s = read_f32(raw + OFF_TS);
    pp->method = raw[OFF_METHOD] == 0u ? LAT_METHOD_CARE : LAT_METHOD_DARE;
}

static lat_table_status_t check_layout(lat_table_t *t, const uint8_t *raw)
{
    const uint64_t expected_total =
        (uint64_t)LAT_TABLE_HEADER_BYTES + (uint64_t)t->n_rows * ROW_BYTES + CRC_BYTES;
    if (read_u16(raw + OFF_HEADER_BYTES) != LAT_TABLE_HEADER_BYTES ||
        read_u32(raw + OFF_TOTAL_BYTES) != expected_total || raw[OFF_METHOD] > 1u ||
        read_u16(raw + OFF_RESERVED) != 0u || t->n_segments < 1u ||
        t->n_segments > LAT_TABLE_MAX_SEGMENTS || !isfinite(t->v_min_m_s) ||
        !isfinite(t->v_max_m_s) || !segments_valid(t, raw) || !gains_finite(t->rows, t->n_rows)) {
        return LAT_TABLE_ERR_LAYOUT;
    }
    return LAT_TABLE_OK;
}

lat_table_status_t lat_table_open(lat_table_t *out, const void *bytes, size_t len)
{
    memset(out, 0, sizeof *out);
    const uint8_t *raw = bytes;
    if (bytes == NULL || len < (size_t)LAT_TABLE_HEADER_BYTES + CRC_BYTES) {
        return LAT_TABLE_ERR_SIZE;
    }
    if (memcmp(raw + OFF_MAGIC, LAT_TABLE_MAGIC, 4) != 0) {
        return LAT_TABLE_ERR_MAGIC;
    }
    if (read_u16(raw + OFF_VERSION) != LAT_TABLE_VERSION) {
        return LAT_TABLE_ERR_VERSION;
    }
    if (read_u32(raw + OFF_TOTAL_BYTES) != len) {
        return LAT_TABLE_ERR_SIZE;
    }
    if (lat_crc32_update(0, raw, len - CRC_BYTES) != read_u32(raw + len - CRC_BYTES)) {
        return LAT_TABLE_ERR_CRC;
    }
    /* rows are read in place as float32: the image must be aligned (little-endian host) */
    if (((uintptr_t)raw & 3u) != 0u) {
        return LAT_TABLE_ERR_LAYOUT;
    }
    lat_table_t t = {
        .bytes = raw,
        .rows = (const float *)(const void *)(raw + LAT_TABLE_HEADER_BYTES),
        .n_rows = read_u32(raw + OFF_N_ROWS),
        .n_segments = raw[OFF_N_SEGMENTS],
        .v_min_m_s = read_f32(raw + OFF_V_MIN),
        .v_max_m_s = read_f32(raw + OFF_V_MAX),
    };
    const lat_table_status_t st = check_layout(&t, raw);
    if (st != LAT_TABLE_OK) {
        return st;
    }
    read_params(&t.params, raw);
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
    }
    return "unknown status";
}

void lat_table_gain_at(const lat_table_t *t, float vx_m_s, float k_out[LAT_N_STATES])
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
    const float *lo = t->rows + (size_t)(s->first_row + cell) * LAT_N_STATES;
    const float *hi = lo + LAT_N_STATES;
    for (uint32_t i = 0; i < LAT_N_STATES; i++) {
        k_out[i] = lo[i] + frac * (hi[i] - lo[i]);
    }
}
