/*
 * lat_trig.h — the core's own sine and cosine in float32, so every target computes the same
 * bits: libm's sinf/cosf differ in their last bits between C libraries (glibc on the host,
 * newlib on Cortex-M), and with them the whole float cycle. These use only IEEE-754 single
 * precision +, −, × (no fused multiply-add: the core builds with -ffp-contract=off), so x86-64
 * SSE and a Cortex-M4F FPU give bit-identical results.
 *
 * Method: x = k·π/2 + r with k = nearest integer to x·2/π and |r| ≤ π/4 (+ a few ulps),
 * r = x − k·P1 − k·P2 − k·P3 − k·P4 where P1+P2+P3+P4 = π/2 to 2^-63 (Cody–Waite: P1..P3 have
 * 11 significant bits, so k·Pi is exact for |k| < 2^13 and x − k·P1 is exact), then the
 * minimax polynomials of Cephes' sinf/cosf on [−π/4, π/4] (degree 7 odd / 8 even), the quadrant
 * k mod 4 choosing which and its sign. For |x| > LAT_TRIG_EXACT_RAD the argument is first
 * wrapped to (−π, π] (lat_angle_wrap, a few ulps of |x| off the exact reduction).
 *
 * Accuracy against float64 sin/cos of the same float32 argument, measured by
 * tests/python/test_lat_trig.py over 3·10^6 arguments (numpy float64 oracle), in ulps of the
 * float32 result (near a zero of sin or cos too):
 *   |x| ≤ 100 rad:                ≤ 1.6 ulp (measured 1.55; glibc's sinf: < 1)
 *   |x| ≤ LAT_TRIG_EXACT_RAD:     ≤ 2.5 ulp (measured 2.33)
 *   beyond:                       absolute error ≤ |x|·2^-23 (the wrapping's; 0.03 at 10^6 rad)
 * sin(±0) = +0, cos(±0) = 1 exactly. NaN and ±inf give NaN. Pure, re-entrant; cost: ~22 float operations, two branches.
 */
#ifndef LAT_TRIG_H
#define LAT_TRIG_H

/** Below this |x| (rad) the argument reduction is exact to the float32 result: 2^13·P1. */
#define LAT_TRIG_EXACT_RAD 12864.0f

/** sin and cos of one argument (both from one reduction). */
typedef struct {
    float sin;
    float cos;
} lat_sincos_t;

/** sin(x_rad) and cos(x_rad) as above. */
lat_sincos_t lat_sincos(float x_rad);

/** sin(x_rad) as lat_sincos(x_rad).sin (same bits). */
float lat_sin(float x_rad);

/** cos(x_rad) as lat_sincos(x_rad).cos (same bits). */
float lat_cos(float x_rad);

#endif /* LAT_TRIG_H */
