/* test_support.c — shared helpers of the core tests (see core_test.h). */
#include "core_test.h"

#include <complex.h>
#include <string.h>
#include <zlib.h>

double test_rng_uniform(test_rng_t *rng, double lo, double hi)
{
    rng->s ^= rng->s >> 12;
    rng->s ^= rng->s << 25;
    rng->s ^= rng->s >> 27;
    const uint64_t r = rng->s * 2685821657736338717ull;
    return lo + (hi - lo) * ((double)(r >> 11) / 9007199254740992.0);
}

double test_rng_gauss(test_rng_t *rng, double sigma)
{
    const double u1 = test_rng_uniform(rng, 1e-12, 1.0);
    const double u2 = test_rng_uniform(rng, 0.0, 1.0);
    return sigma * sqrt(-2.0 * log(u1)) * cos(2.0 * M_PI * u2);
}

lat_vehicle_t test_sedan(void)
{
    const lat_vehicle_t v = {
        .a_m = 1.015f, .b_m = 1.895f, .cf_n_rad = -110000.0f, .cr_n_rad = -110000.0f,
        .m_kg = 1412.0f, .iz_kg_m2 = 1536.7f, .max_steer_rad = 0.5f,
        .max_steer_rate_rad_s = 0.8f, .preview_time_s = 0.0f, .engage_speed_m_s = 1.0f,
        .theta_ref = LAT_THETA_REF_SEED,
    };
    return v;
}

lat_vehicle_t test_random_chassis(test_rng_t *rng)
{
    lat_vehicle_t v = test_sedan();
    v.m_kg = (float)test_rng_uniform(rng, 1000.0, 2500.0);
    v.iz_kg_m2 = (float)test_rng_uniform(rng, 1200.0, 4500.0);
    v.a_m = (float)test_rng_uniform(rng, 1.0, 1.8);
    v.b_m = (float)test_rng_uniform(rng, 1.0, 1.8);
    v.cf_n_rad = (float)-test_rng_uniform(rng, 60000.0, 200000.0);
    v.cr_n_rad = (float)-test_rng_uniform(rng, 60000.0, 200000.0);
    return v;
}

double test_lateral_lead_m(const lat_vehicle_t *v, double vx)
{
    /* m(v̇y + vx·r) = Ff + Fr, Iz·ṙ = a·Ff − b·Fr, Ff = cf·((vy + a·r)/vx − δ),
     * Fr = cr·(vy − b·r)/vx (slip angles with the project's negative stiffness) */
    const double a = v->a_m, b = v->b_m, cf = v->cf_n_rad, cr = v->cr_n_rad;
    const double m = v->m_kg, iz = v->iz_kg_m2, w = 1e-3;
    const double complex s = I * w;
    /* [m·s − (cf+cr)/vx, m·vx − (a·cf − b·cr)/vx; −(a·cf − b·cr)/vx, Iz·s − (a²cf + b²cr)/vx]
     * · [vy; r] = [−cf; −a·cf]·δ */
    const double complex m11 = m * s - (cf + cr) / vx, m12 = m * vx - (a * cf - b * cr) / vx;
    const double complex m21 = -(a * cf - b * cr) / vx, m22 = iz * s - (a * a * cf + b * b * cr) / vx;
    const double complex r1 = -cf, r2 = -a * cf;
    const double complex det = m11 * m22 - m12 * m21;
    const double complex vy = (r1 * m22 - m12 * r2) / det, r = (m11 * r2 - m21 * r1) / det;
    const double complex ay = s * vy + vx * r;
    return -carg(ay) / w * vx;
}

void test_put_u16(uint8_t *p, uint32_t v)
{
    p[0] = (uint8_t)v;
    p[1] = (uint8_t)(v >> 8);
}

void test_put_u32(uint8_t *p, uint32_t v)
{
    for (unsigned i = 0; i < 4; i++) {
        p[i] = (uint8_t)(v >> (8 * i));
    }
}

void test_put_f32(uint8_t *p, float v)
{
    uint32_t bits;
    memcpy(&bits, &v, sizeof bits);
    test_put_u32(p, bits);
}

void test_table_reseal(uint8_t *bytes, size_t len)
{
    const uLong crc = crc32(0L, bytes, (uInt)(len - 4));
    test_put_u32(bytes + len - 4, (uint32_t)crc);
}

/* m and θ of D = m·ts + θ; a D within 1e-6 periods of a whole number is that number. */
static void split_delay(double delay_s, double ts_s, uint32_t *m, double *theta_s)
{
    const double periods = delay_s / ts_s;
    const double whole = round(periods);
    const bool on_period = fabs(periods - whole) <= 1e-6;
    *m = (uint32_t)(on_period ? whole : floor(periods));
    *theta_s = on_period ? 0.0 : delay_s - *m * ts_s;
}

size_t test_table_build_method(uint32_t *buf, size_t cap_bytes, const test_segment_t *segs,
                               unsigned n_segs, lat_method_t method, double delay_s,
                               test_gain_fn gain)
{
    uint32_t m;
    double theta;
    split_delay(delay_s, 0.01, &m, &theta);
    const uint32_t n_delay =
        method == LAT_METHOD_DARE_ACTUATOR ? (theta > 0.0 ? m + 1u : (m > 1u ? m : 1u)) : 0u;
    const uint32_t n_gains = method == LAT_METHOD_DARE_ACTUATOR ? 5u + n_delay : 4u;
    return test_table_build_layout(buf, cap_bytes, segs, n_segs, method, delay_s, n_delay,
                                   n_gains, gain);
}

size_t test_table_build_layout(uint32_t *buf, size_t cap_bytes, const test_segment_t *segs,
                               unsigned n_segs, lat_method_t method, double delay_s,
                               uint32_t n_delay, uint32_t n_gains, test_gain_fn gain)
{
    const double ts = 0.01, lag = 0.1;
    uint32_t m;
    double theta;
    split_delay(delay_s, ts, &m, &theta);
    uint32_t n_rows = 0;
    for (unsigned i = 0; i < n_segs; i++) {
        n_rows += segs[i].n_points;
    }
    const size_t row_bytes = 4u * n_gains;
    const size_t len = 404u + (row_bytes + 16u) * (size_t)n_rows + 4u;
    if (len > cap_bytes) {
        return 0;
    }
    uint8_t *p = (uint8_t *)buf;
    memset(p, 0, len);
    memcpy(p, "LQRK", 4);
    test_put_u16(p + 4, 2);
    test_put_u16(p + 6, 404);
    test_put_u32(p + 8, (uint32_t)len);
    test_put_u32(p + 12, n_rows);
    p[16] = (uint8_t)method;
    p[17] = (uint8_t)n_segs;
    p[18] = (uint8_t)n_gains;
    p[19] = (uint8_t)n_delay;
    const lat_vehicle_t v = test_sedan();
    const float params[] = { v.a_m, v.b_m, v.cf_n_rad, v.cr_n_rad, v.m_kg, v.iz_kg_m2,
                             (float)ts };
    for (unsigned i = 0; i < sizeof params / sizeof params[0]; i++) {
        test_put_f32(p + 20 + 4 * i, params[i]);
    }
    const test_segment_t *last = &segs[n_segs - 1];
    test_put_f32(p + 48, (float)segs[0].v0);
    test_put_f32(p + 52, (float)(last->v0 + last->dv * (last->n_points - 1)));
    test_put_f32(p + 56, (float)delay_s);
    test_put_f32(p + 60, (float)lag);
    test_put_f32(p + 64, (float)exp(-ts / lag));
    test_put_f32(p + 68, (float)(1.0 - exp(-(ts - theta) / lag)));
    test_put_f32(p + 72, (float)(exp(-(ts - theta) / lag) * (1.0 - exp(-theta / lag))));
    test_put_u32(p + 76, m);
    test_put_u32(p + 80, 1);                 /* one weight row, at 0 m/s */
    for (unsigned i = 0; i < 4; i++) {
        test_put_f32(p + 116 + 4 * i, (float)(i + 1));
    }
    test_put_f32(p + 244, 10.0f);
    uint32_t row = 0;
    uint8_t *rows = p + 404;
    uint8_t *cert = rows + row_bytes * n_rows;
    for (unsigned s = 0; s < n_segs; s++) {
        uint8_t *d = p + 276 + 16 * s;
        test_put_f32(d, (float)segs[s].v0);
        test_put_f32(d + 4, (float)segs[s].dv);
        test_put_u32(d + 8, segs[s].n_points);
        test_put_u32(d + 12, row);
        for (uint32_t j = 0; j < segs[s].n_points; j++, row++) {
            const double speed = segs[s].v0 + segs[s].dv * j;
            for (unsigned i = 0; i < n_gains; i++) {
                test_put_f32(rows + row_bytes * row + 4 * i, (float)gain(speed, i));
            }
            const float c[] = { 0.5f, 0.1f, 0.5f, 2.0f };
            for (unsigned i = 0; i < 4; i++) {
                test_put_f32(cert + 16 * row + 4 * i, c[i]);
            }
        }
    }
    test_table_reseal(p, len);
    return len;
}

size_t test_table_build(uint32_t *buf, size_t cap_bytes, const test_segment_t *segs,
                        unsigned n_segs, test_gain_fn gain)
{
    return test_table_build_method(buf, cap_bytes, segs, n_segs, LAT_METHOD_CARE, 0.03, gain);
}
