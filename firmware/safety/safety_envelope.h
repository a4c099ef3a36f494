/*
 * safety_envelope.h — the last check before the bus: every ACTIVE STEERING_CMD angle, as
 * encoded, against ISO 11270-style limits of a steady-state bicycle model.
 *
 * It is independent of the controller: it sees only the raw STEER_ANGLE about to be sent, the
 * raw STEER_ANGLE of the previous frame, the measured speed, and one const limits struct built
 * once from the vehicle file. Like opendbc's safety checks it works in CAN units (raw STEER_ANGLE
 * steps of angle_lsb_rad), so the value checked is bit for bit the value on the bus.
 *
 * The relation (steady state at constant speed v, understeer gradient K, wheelbase L):
 *     a_y = v²·δ / (L + K⁺·v²)    so  δ per unit a_y is g(v) = (L + K⁺·v²) / v²,  K⁺ = max(K, 0)
 * An oversteering vehicle (K < 0) has a critical speed √(L/−K) above which the steady-state model
 * has no meaning; it is bounded kinematically instead, a_y = v²·δ/L (Apollo's atan(a·L/v²)).
 * Below the critical speed that is the looser of the two (the car's steady state gives
 * L/(L + K·v²) times more a_y than the kinematic figure), and above it too tight to catch the
 * car's unstable yaw mode: an open limit of this angle-only envelope (README, robustness sweep).
 *   angle bound   A(v) = min(max_steer, max_lat_accel · g(v))
 *   step bound    S(v) = min(max_steer_rate · cycle, max_lat_jerk · cycle · g(v))
 * with g = +∞ at v = 0 (only max_steer / max_steer_rate bound a standing car). Negative v
 * (reverse) counts as |v|; a non-finite v as v = +∞ (g → K⁺).
 * In raw steps, with ⌊x⌋' = floor(x + 1e-3) (a bound within a thousandth of a step counts as
 * that step, so 0.6 rad / 1e-4 rad is 6000 steps whatever float32 makes of the division):
 *     A_raw = ⌊A / lsb⌋'
 *     S_raw = min(⌊max_steer_rate · cycle / lsb⌋' + 1, ⌊max_lat_jerk · cycle · g(v) / lsb⌋')
 *     out = clamp(clamp(raw, prev − S_raw, prev + S_raw), −A_raw, A_raw)
 * The one step on the rate part allows for rounding: the controller limits its unrounded angle
 * to max_steer_rate·cycle, and both frames round to the nearest step. The lateral-acceleration
 * and jerk parts have no such allowance: they are the hard ISO limits.
 * The angle bound is applied last: when the previous frame was itself beyond A (the speed rose,
 * or the first active frame starts from a measured angle beyond it) the angle bound wins over
 * the step bound.
 *
 * Pure, re-entrant, O(1): a handful of float operations, no allocation; portable C11.
 */
#ifndef SAFETY_ENVELOPE_H
#define SAFETY_ENVELOPE_H

#include <stdbool.h>
#include <stdint.h>

/** The limits, in SI units; build once with safety_limits_init, then read-only. */
typedef struct {
    float wheelbase_m;                /**< L = a + b, > 0 */
    float understeer_gradient_rad_m_s2; /**< K⁺ = max(0, (m/L)·(b/(−cf) − a/(−cr))), rad per m/s² */
    float max_lat_accel_m_s2;         /**< > 0 */
    float max_lat_jerk_m_s3;          /**< > 0 */
    float max_steer_rad;              /**< > 0 */
    float max_steer_rate_rad_s;       /**< > 0 */
    float cycle_s;                    /**< the period between two STEERING_CMD frames, > 0 */
    float angle_lsb_rad;              /**< STEER_ANGLE resolution (the DBC factor), > 0 */
} safety_limits_t;

/** The bicycle-model and limit parameters safety_limits_init takes (vehicle-file values). */
typedef struct {
    float a_m, b_m;          /**< CoG to front / rear axle, > 0 */
    float cf_n_rad, cr_n_rad; /**< axle cornering stiffness, < 0 (F = C·α) */
    float m_kg;              /**< > 0 */
    float max_lat_accel_m_s2, max_lat_jerk_m_s3;
    float max_steer_rad, max_steer_rate_rad_s;
    float cycle_s;
    float angle_lsb_rad;
} safety_vehicle_t;

/**
 * Derive the limits from the vehicle parameters. Returns false (out zeroed) when any input is
 * non-finite or outside its range above. O(1).
 */
bool safety_limits_init(safety_limits_t *out, const safety_vehicle_t *v);

/** Slack of the raw bounds, in steps (see ⌊x⌋' above). */
#define SAFETY_RAW_SLACK 1e-3f

/** g(v) = (L + K⁺·v²)/v², rad of δ per m/s² of steady-state lateral acceleration (+∞ at v = 0). */
float safety_rad_per_lat_accel(const safety_limits_t *lim, float vx_m_s);

/**
 * The envelope at the transmit point: `raw` is the STEER_ANGLE about to be sent (raw steps),
 * `prev_raw` the STEER_ANGLE of the previous STEERING_CMD frame, `vx_m_s` the latest measured
 * speed. Returns the raw angle to send (== raw when inside) and sets *clamped when it differs.
 */
int32_t safety_envelope_check_raw(const safety_limits_t *lim, float vx_m_s, int32_t raw,
                                  int32_t prev_raw, bool *clamped);

#endif /* SAFETY_ENVELOPE_H */
