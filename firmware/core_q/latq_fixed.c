/* latq_fixed.c — saturating arithmetic, float32 → Q conversion and binary angles. */
#include "latq_fixed.h"

#include <string.h>

/* π in Q29 and 4/π in Q30, both rounded to nearest */
#define PI_Q29 1686629713
#define FOUR_OVER_PI_Q30 1367130551u

int32_t latq_sat32(int64_t v, uint32_t *sat)
{
    if (v > INT32_MAX) {
        (*sat)++;
        return INT32_MAX;
    }
    if (v < INT32_MIN) {
        (*sat)++;
        return INT32_MIN;
    }
    return (int32_t)v;
}

int32_t latq_add(int32_t a, int32_t b, uint32_t *sat)
{
    return latq_sat32((int64_t)a + b, sat);
}

int32_t latq_sub(int32_t a, int32_t b, uint32_t *sat)
{
    return latq_sat32((int64_t)a - b, sat);
}

int64_t latq_asr64(int64_t v, unsigned shift)
{
    /* C11 6.5.7p5 leaves >> of a negative value to the implementation: shift magnitudes as
     * uint64 instead. For v < 0, −(v + 1) = ~v ≥ 0 (no overflow, even at INT64_MIN) and
     * ⌊v / 2^s⌋ = −⌊(−v − 1) / 2^s⌋ − 1. */
    if (v >= 0) {
        const uint64_t q = (uint64_t)v >> shift;
        return (int64_t)q;
    }
    const uint64_t q = (uint64_t)(-(v + 1)) >> shift;
    return -(int64_t)q - 1;
}

int64_t latq_round_shift(int64_t v, unsigned shift)
{
    const uint64_t half = UINT64_C(1) << (shift - 1u);
    return latq_asr64(v + (int64_t)half, shift);
}

int32_t latq_mul(int32_t a, int32_t b, unsigned shift, uint32_t *sat)
{
    return latq_sat32(latq_round_shift((int64_t)a * b, shift), sat);
}

int32_t latq_narrow(int64_t v, unsigned shift, uint32_t *sat)
{
    /* from 2^62 on the rounding add could overflow: round ⌊v/2⌋ by shift − 1 instead, the same
     * ⌊v/2^shift + 1/2⌋ (nested floors); with shift 1 such a v saturates whatever the rounding */
    const int64_t big = INT64_C(4611686018427387904); /* 2^62 */
    if (v >= big || v <= -big) {
        const int64_t half_v = latq_asr64(v, 1u);
        return latq_sat32(shift == 1u ? half_v : latq_round_shift(half_v, shift - 1u), sat);
    }
    return latq_sat32(latq_round_shift(v, shift), sat);
}

int64_t latq_add64(int64_t a, int64_t b, uint32_t *sat)
{
    int64_t s;
    if (__builtin_add_overflow(a, b, &s)) {
        (*sat)++;
        return a > 0 ? INT64_MAX : -INT64_MAX;
    }
    return s;
}

int32_t latq_dot2(int32_t a1, int32_t b1, int32_t a2, int32_t b2, unsigned shift, uint32_t *sat)
{
    return latq_narrow(latq_add64((int64_t)a1 * b1, (int64_t)a2 * b2, sat), shift, sat);
}

bool latq_from_f32(float x, unsigned frac, int64_t *out)
{
    uint32_t bits;
    (void)memcpy(&bits, &x, sizeof bits);
    const uint32_t biased = (bits >> 23) & 0xFFu;
    const uint64_t mant = (uint64_t)bits & 0x7FFFFFu;
    *out = 0;
    if (biased == 0xFFu) {
        return false; /* NaN or ±inf */
    }
    /* |x| = m · 2^e exactly: normal numbers carry the hidden bit, subnormals have e = −149 */
    const uint64_t m = biased == 0u ? mant : (mant | 0x800000u);
    const int e = (biased == 0u ? -149 : (int)biased - 150) + (int)frac;
    uint64_t mag;
    if (e >= 0) {
        if (e > 38) { /* m < 2^24, so m·2^e < 2^62 exactly when e ≤ 38 */
            return false;
        }
        mag = m << (unsigned)e;
    } else if (e < -25) {
        mag = 0; /* below half an lsb */
    } else {
        const unsigned down = (unsigned)-e;
        mag = (m + (UINT64_C(1) << (down - 1u))) >> down;
    }
    *out = (bits >> 31) != 0u ? -(int64_t)mag : (int64_t)mag;
    return true;
}

bool latq_from_f32_i32(float x, unsigned frac, int32_t *out)
{
    int64_t v;
    *out = 0;
    if (!latq_from_f32(x, frac, &v) || v > INT32_MAX || v < INT32_MIN) {
        return false;
    }
    *out = (int32_t)v;
    return true;
}

latq_bam_t latq_bam_from_rad_q29(int64_t rad_q29)
{
    /* bam = rad_q29 · (4/π) / 2^30 mod 2^32. Split the two's-complement bits as hi·2^32 + lo:
     * hi·2^32·K/2^30 = hi·K·4 is an integer (exact mod 2^32 in uint32 arithmetic) and lo·K
     * fits a uint64; the input's sign and any whole turns disappear in the modulo. */
    const uint64_t u = (uint64_t)rad_q29;
    const uint32_t hi = (uint32_t)(u >> 32);
    const uint32_t lo = (uint32_t)u;
    const uint32_t from_hi = hi * (FOUR_OVER_PI_Q30 << 2);
    const uint32_t from_lo = (uint32_t)(((uint64_t)lo * FOUR_OVER_PI_Q30 + (1u << 29)) >> 30);
    return from_hi + from_lo;
}

int32_t latq_bam_signed(latq_bam_t a)
{
    /* two's complement without an implementation-defined conversion */
    const uint32_t inverse = ~a;
    return a < 0x80000000u ? (int32_t)a : -(int32_t)inverse - 1;
}

int32_t latq_bam_to_rad_q29(latq_bam_t a)
{
    /* rad = bam · π / 2^31; |result| ≤ π·2^29 < 2^31 */
    return (int32_t)latq_round_shift((int64_t)latq_bam_signed(a) * PI_Q29, 31);
}
