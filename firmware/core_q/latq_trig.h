/*
 * latq_trig.h — sine and cosine of a binary angle without libm.
 *
 * The angle is reduced to a quadrant q and a remainder r ∈ [−π/4, π/4) (exact, integer bits of
 * the BAM); r is taken to rad in Q31, and sin r, cos r come from least-squares polynomials in r²
 * on that interval (sin: degree 9, cos: degree 8; truncation error < 1e-10), evaluated by Horner
 * in Q31; the quadrant swaps and negates them. Maximum error against the exact value: 2e-9
 * (about 2 lsb of the Q30 result; tests/unit/core_q sweeps 2^20 angles plus the quadrant edges
 * and measures 1.2e-9). No atan2: headings are differenced as binary angles (wrapping is
 * free), so the cycle never needs an arctangent.
 */
#ifndef LATQ_TRIG_H
#define LATQ_TRIG_H

#include "latq_types.h"

typedef struct {
    int32_t sin_q30; /**< in [−2^30, 2^30] */
    int32_t cos_q30;
} latq_sincos_t;

/** sin and cos of `a` in Q30. Pure; cost: ~12 32×32→64 multiplies. */
latq_sincos_t latq_sincos(latq_bam_t a);

#endif /* LATQ_TRIG_H */
