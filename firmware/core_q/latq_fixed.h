/*
 * latq_fixed.h — the fixed-point primitives every latq_ module is written in: saturating int32
 * results of int64 intermediates, a rounding multiply-and-shift, the exact float32 → Q
 * conversion, and binary angles (BAM, latq_types.h).
 *
 * Rounding: a result that drops `shift` bits is rounded to nearest, ties towards +∞
 * (⌊(v + 2^(shift−1)) / 2^shift⌋, by latq_asr64: no right shift of a negative value, which
 * C11 leaves to the implementation). Saturation: a result outside int32 becomes INT32_MIN or INT32_MAX
 * and adds one to *sat (which must not be NULL). All functions are pure apart from *sat, O(1),
 * and use no float arithmetic.
 */
#ifndef LATQ_FIXED_H
#define LATQ_FIXED_H

#include <stdbool.h>
#include <stdint.h>

#include "latq_types.h"

/** v saturated to int32 (counting a saturation in *sat when it acted). */
int32_t latq_sat32(int64_t v, uint32_t *sat);

/** a + b and a − b, saturated. */
int32_t latq_add(int32_t a, int32_t b, uint32_t *sat);
int32_t latq_sub(int32_t a, int32_t b, uint32_t *sat);

/** ⌊v / 2^shift⌋ (shift 0..63) for any v: the arithmetic right shift, in defined C. */
int64_t latq_asr64(int64_t v, unsigned shift);

/** v / 2^shift rounded (shift 1..62, |v| < 2^62 so the rounding add cannot overflow). */
int64_t latq_round_shift(int64_t v, unsigned shift);

/** a·b / 2^shift, rounded and saturated (a Q(fa + fb) product comes out in Q(fa + fb − shift)). */
int32_t latq_mul(int32_t a, int32_t b, unsigned shift, uint32_t *sat);

/** (a1·b1 + a2·b2) / 2^shift rounded and saturated (the int64 sum saturates too). */
int32_t latq_dot2(int32_t a1, int32_t b1, int32_t a2, int32_t b2, unsigned shift, uint32_t *sat);

/** v / 2^shift (shift 1..62) rounded, then saturated to int32: any int64 v. */
int32_t latq_narrow(int64_t v, unsigned shift, uint32_t *sat);

/** a + b in int64, saturated to ±INT64_MAX (counting). */
int64_t latq_add64(int64_t a, int64_t b, uint32_t *sat);

/**
 * x · 2^frac rounded to nearest (ties away from zero) into *out, exactly (from the float's bits,
 * no float arithmetic): false for NaN, ±inf or |x·2^frac| ≥ 2^62 (then *out = 0). frac ≤ 62.
 */
bool latq_from_f32(float x, unsigned frac, int64_t *out);

/** latq_from_f32 into an int32: false also when the result does not fit an int32. */
bool latq_from_f32_i32(float x, unsigned frac, int32_t *out);

/** An angle in rad (Q29, any magnitude) as a binary angle, modulo one turn. Error: ≤ 0.5 unit
 *  of rounding plus |angle|/4 units (4/π is a Q30 constant), i.e. 7e-10 + 3.7e-10·|angle| rad:
 *  below 5e-9 rad for |angle| < 10 rad. */
latq_bam_t latq_bam_from_rad_q29(int64_t rad_q29);

/** A binary angle as a signed count: [−2^31, 2^31) ↔ [−π, π). */
int32_t latq_bam_signed(latq_bam_t a);

/** A binary angle in rad, Q29, in [−π, π). */
int32_t latq_bam_to_rad_q29(latq_bam_t a);

#endif /* LATQ_FIXED_H */
