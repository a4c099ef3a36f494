/*
 * safety_envelope.h — the last check before the bus: every ACTIVE STEERING_CMD angle, as
 * encoded, against ISO 11270-style limits of a steady-state bicycle model.
 *
 * It is independent of the controller: it sees only the raw STEER_ANGLE about to be sent, the
 * raw STEER_ANGLE of the previous frame, the measured speed and yaw rate, and one const limits
 * struct built once from the vehicle file. Like opendbc's safety checks it works in CAN units
 * (raw STEER_ANGLE steps of angle_lsb_rad), so the value checked is bit for bit the value on the
 * bus.
 *
 * The relation (steady state at constant speed v, understeer gradient K, wheelbase L):
 *     a_y = v²·δ / (L + K·v²)    so  δ per unit a_y is g(v) = max(L + K·v², 0) / v²
 * An oversteering vehicle (K < 0) has a critical speed √(L/−K): as v nears it L + K·v² → 0, the
 * yaw gain grows without bound (g → 0), and beyond it the car's yaw mode is open-loop unstable:
 * any δ towards the turn raises a_y without bound (g = 0).
 *   step bound    S(v) = min(max_steer_rate · cycle, max_lat_jerk · cycle · g(v))
 *   angle bound   A(v) = min(max_steer, max_lat_accel · g(v))  while L + K·v² > f·L,
 *                 A(v) = max_steer                              above (f = SAFETY_STEADY_STATE_MIN_FRACTION)
 * with g = +∞ at v = 0 (only max_steer / max_steer_rate bound a standing car). Negative v
 * (reverse) counts as |v|; a non-finite v as v = +∞ (g → max(K, 0): an oversteering or neutral
 * car is then held at 0 rad).
 * Both bound what ISO 11270 is about, the lateral acceleration and jerk the system causes, so the
 * measured a_y,meas = v·r (r the yaw rate) decides which steps cause any. δ and a_y have the same
 * sign in steady state (forwards and in reverse); with s = sign(v·r) (0 when 0 or non-finite):
 *   - a step towards −s lowers |a_y|: bounded by max_steer_rate only (+ the rounding step), so the
 *     envelope never slows the way back from a lateral acceleration;
 *   - a step towards s (either way when s = 0) is bounded by S(v): for an oversteering car at or
 *     beyond its critical speed that is 0, every step that would raise |a_y| is refused;
 *   - the angle is within [−A, A], except that while |v·r| > max_lat_accel a command on the −s
 *     side (counter-steer) may go to max_steer.
 * Why the angle bound ends at f·L for K < 0 (measured on the robustness sweep, README): a
 * steady-state bound max_lat_accel·g goes to 0 at the critical speed and holds the command
 * where the unstable yaw mode needs room, and the kinematic bound v²·δ/L used before was both
 * too tight above the critical speed (~0.03 rad at 100 km/h: most of the sweep's divergences)
 * and, below it, looser than the car (it let the car reach L/(L + K·v²) times max_lat_accel).
 * Above f·L the step rule bounds the lateral acceleration through the car's own yaw rate. With
 * f = 0.2 the sweep's known failing oversteering draws diverge least (f = 0.36: one run more,
 * on iso-dlc-60 at 0.89×; f = 0.1: the same as 0.2).
 * In raw steps, with ⌊x⌋' = floor(x + 1e-3) (a bound within a thousandth of a step counts as
 * that step, so 0.6 rad / 1e-4 rad is 6000 steps whatever float32 makes of the division):
 *     A_raw = ⌊A / lsb⌋',  M_raw = ⌊max_steer / lsb⌋',  R_raw = ⌊max_steer_rate · cycle / lsb⌋' + 1
 *     S_raw = min(R_raw, ⌊max_lat_jerk · cycle · g(v) / lsb⌋')
 *     up = R_raw if s < 0 else S_raw,   down = R_raw if s > 0 else S_raw
 *     lo = −M_raw if (over and s > 0) else −A_raw,   hi = M_raw if (over and s < 0) else A_raw
 *     out = clamp(clamp(raw, prev − down, prev + up), lo, hi),   over: |v·r| > max_lat_accel
 * The one step on the rate part allows for rounding: the controller limits its unrounded angle
 * to max_steer_rate·cycle, and both frames round to the nearest step. The lateral-acceleration
 * and jerk parts have no such allowance: they are the hard ISO limits.
 * The angle bound is applied last: when the previous frame was itself beyond it (the speed rose,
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
    float understeer_gradient_rad_m_s2; /**< K = (m/L)·(b/(−cf) − a/(−cr)), rad per m/s²; < 0 oversteer */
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

/**
 * Below this fraction of L, L + K·v² (an oversteering car at or above √0.8 ≈ 0.89 of its
 * critical speed, where its steady-state yaw gain is 5 times the kinematic one) bounds no angle.
 */
#define SAFETY_STEADY_STATE_MIN_FRACTION 0.2f

/**
 * g(v) = max(L + K·v², 0)/v², rad of δ per m/s² of steady-state lateral acceleration (+∞ at
 * v = 0, max(K, 0) for a non-finite v). O(1).
 */
float safety_rad_per_lat_accel(const safety_limits_t *lim, float vx_m_s);

/**
 * Whether the steady state bounds the angle at vx_m_s: L + K·v² > SAFETY_STEADY_STATE_MIN_FRACTION·L
 * (always for K >= 0; for K < 0 below 0.89× the critical speed); true for a non-finite v. O(1).
 */
bool safety_steady_state_bounds_angle(const safety_limits_t *lim, float vx_m_s);

/**
 * The envelope at the transmit point: `raw` is the STEER_ANGLE about to be sent (raw steps),
 * `prev_raw` the STEER_ANGLE of the previous STEERING_CMD frame, `vx_m_s` the latest measured
 * speed. Returns the raw angle to send (== raw when inside) and sets *clamped when it differs.
 */
int32_t safety_envelope_check_raw(const safety_limits_t *lim, float vx_m_s, float yaw_rate_rad_s,
                                  int32_t raw, int32_t prev_raw, bool *clamped);

#endif /* SAFETY_ENVELOPE_H */
