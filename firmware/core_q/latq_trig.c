/* latq_trig.c — sin/cos of a binary angle by quadrant reduction and two polynomials. */
#include "latq_trig.h"

#include "latq_fixed.h"

/* π in Q29 (the remainder in BAM units times π is rad in Q31) */
#define PI_Q29 1686629713

static int32_t mul_q31(int32_t a, int32_t b)
{
    /* |a|, |b| < 2^31 and one of them < 1 in value: the result fits, no saturation */
    return (int32_t)latq_round_shift((int64_t)a * b, 31);
}

/* c[0]·x + c[1]·x² + c[2]·x³ + c[3]·x⁴ by Horner, x = r² in Q31 */
static int32_t poly4(const int32_t c[4], int32_t x)
{
    int32_t p = c[3];
    for (int i = 2; i >= 0; i--) {
        p = c[i] + mul_q31(x, p);
    }
    return mul_q31(x, p);
}

latq_sincos_t latq_sincos(latq_bam_t a)
{
    /* sin r = r·(1 + s1·r² + s2·r⁴ + s3·r⁶ + s4·r⁸), cos r = 1 + c1·r² + … + c4·r⁸;
     * coefficients in Q31, least squares on Chebyshev nodes over |r| ≤ π/4 (max truncation
     * error 4e-12 and 6e-11) */
    static const int32_t SIN_Q31[4] = { -357913941, 17895688, -426046, 5837 };
    static const int32_t COS_Q31[4] = { -1073741818, 89478391, -2982156, 52375 };
    /* quadrant of a + π/4, and the remainder in [−2^29, 2^29) BAM units */
    const uint32_t quadrant = (a + 0x20000000u) >> 30;
    const int32_t rem = latq_bam_signed(a - (quadrant << 30));
    const int32_t r = (int32_t)latq_round_shift((int64_t)rem * PI_Q29, 29); /* rad, Q31 */
    const int32_t r2 = mul_q31(r, r);
    /* sin: r + r·P(r²) in Q31, then Q30; cos: 1 + Q(r²), 1 = 2^31 in Q31, then Q30 */
    const int32_t s = (int32_t)latq_round_shift((int64_t)r + mul_q31(r, poly4(SIN_Q31, r2)), 1);
    const int32_t c = (int32_t)latq_round_shift(INT64_C(2147483648) + poly4(COS_Q31, r2), 1);
    latq_sincos_t out;
    switch (quadrant) {
    case 0u: out = (latq_sincos_t){ s, c }; break;
    case 1u: out = (latq_sincos_t){ c, -s }; break;
    case 2u: out = (latq_sincos_t){ -s, -c }; break;
    default: out = (latq_sincos_t){ -c, s }; break; /* quadrant 3 (a uint32 >> 30 is 0..3) */
    }
    return out;
}
