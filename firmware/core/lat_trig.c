/* lat_trig.c — float32 sine and cosine, the same bits on every target (see lat_trig.h). */
#include "lat_trig.h"

#include <math.h>
#include <stdint.h>

#include "lat_angle.h"

/* π/2 in four parts (P1..P3 with 11 significant bits, P4 the float32 of the rest) */
#define P1 0x1.92p0f
#define P2 0x1.fb4p-12f
#define P3 0x1.444p-24f
#define P4 0x1.68c234p-39f
#define TWO_OVER_PI 0.636619772367581f
/* 1.5·2^23: adding and subtracting it rounds a float of magnitude < 2^22 to an integer */
#define ROUND_MAGIC 12582912.0f

/* Cephes sinf/cosf minimax coefficients on [−π/4, π/4] */
#define S1 (-1.6666654611e-1f)
#define S2 8.3321608736e-3f
#define S3 (-1.9515295891e-4f)
#define C1 4.166664568298827e-2f
#define C2 (-1.388731625493765e-3f)
#define C3 2.443315711809948e-5f

static float sin_poly(float r, float z)
{
    return r + r * z * (S1 + z * (S2 + z * S3));
}

static float cos_poly(float z)
{
    return (1.0f - 0.5f * z) + z * z * (C1 + z * (C2 + z * C3));
}

lat_sincos_t lat_sincos(float x_rad)
{
    float x = x_rad;
    if (!(x >= -LAT_TRIG_EXACT_RAD && x <= LAT_TRIG_EXACT_RAD)) {
        x = lat_angle_wrap(x); /* NaN for NaN and ±inf */
        if (isnan(x)) {
            const lat_sincos_t nan = {x, x};
            return nan;
        }
    }
    const float k = (x * TWO_OVER_PI + ROUND_MAGIC) - ROUND_MAGIC;
    const float r = (((x - k * P1) - k * P2) - k * P3) - k * P4;
    const float z = r * r;
    const float s = sin_poly(r, z), c = cos_poly(z);
    /* |k| < 2^13 here: the conversion is exact; & 3 of the two's complement is k mod 4 */
    lat_sincos_t out;
    switch ((uint32_t)(int32_t)k & 3u) {
    case 0u:
        out = (lat_sincos_t){s, c};
        break;
    case 1u:
        out = (lat_sincos_t){c, -s};
        break;
    case 2u:
        out = (lat_sincos_t){-s, -c};
        break;
    default:
        out = (lat_sincos_t){-c, s};
        break;
    }
    return out;
}

float lat_sin(float x_rad)
{
    return lat_sincos(x_rad).sin;
}

float lat_cos(float x_rad)
{
    return lat_sincos(x_rad).cos;
}
