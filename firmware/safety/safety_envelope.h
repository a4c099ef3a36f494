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
 *     a_y = v²·δ / (L + K·v²)    so  δ per unit a_y is (L + K·v²) / v²
 * An oversteering vehicle (K < 0) has a critical speed √(L/−K): as v nears it L + K·v² → 0 (the
 * yaw gain grows without bound) and beyond it the car's yaw mode is open-loop unstable and the
 * steady state meaningless. So the two bounds use two gains:
 *   angle bound   A(v) = min(max_steer, max_lat_accel · (L + K·v²)/v²)  while L + K·v² > f·L,
 *                 A(v) = max_steer                                        above,
 *   step bound    S(v) = min(max_steer_rate · cycle, max_lat_jerk · cycle · g(v)),
 *                 g(v) = (L + max(K, 0)·v²)/v²  (an oversteering car's steps: kinematic)
 * with f = SAFETY_STEADY_STATE_MIN_FRACTION (0.36: 0.8× the critical speed), both gains +∞ at
 * v = 0 (only max_steer / max_steer_rate bound a standing car). Negative v (reverse) counts as
 * |v|; a non-finite v as v = +∞ (both gains max(K, 0): an oversteering car is held at 0 rad).
 * Both bound what ISO 11270 is about, the lateral acceleration and jerk the system causes, so the
 * measured a_y,meas = v·r (r the yaw rate) decides which steps cause any. δ and a_y have the same
 * sign in steady state (forwards and in reverse); with s = sign(v·r) (0 when 0 or non-finite)
 * and "over" meaning |v·r| > max_lat_accel:
 *   - a step towards −s lowers |a_y|: bounded by max_steer_rate only (+ the rounding step), so the
 *     envelope never slows the way back from a lateral acceleration;
 *   - a step towards s (either way when s = 0) is bounded by S(v); where no steady state bounds
 *     the angle (L + K·v² <= f·L) and over, it is refused: the measured limit is the bound;
 *   - the angle is within [−A, A], except that while over a command on the −s side
 *     (counter-steer) may go to max_steer.
 * Why so for K < 0, measured on the robustness sweep (README): the kinematic angle bound used
 * before, v²·δ/L, held the command at ~0.03 rad at 100 km/h above the critical speed, too tight
 * to catch the unstable yaw mode (most of the sweep's divergences), and below it let the car
 * reach L/(L + K·v²) times max_lat_accel; the true steady state towards the critical speed, or
 * a jerk bound from the car's own gain (0 beyond it), hold the command so still that the car
 * no longer follows a lane change (3.5 m off, no divergence counted). Above f·L the angle is
 * bounded through the car's own yaw rate instead; f = 0.2 and 0.05 measured the same.
 * In raw steps, with ⌊x⌋' = floor(x + 1e-3) (a bound within a thousandth of a step counts as
 * that step, so 0.6 rad / 1e-4 rad is 6000 steps whatever float32 makes of the division):
 *     A_raw = ⌊A / lsb⌋',  M_raw = ⌊max_steer / lsb⌋',  R_raw = ⌊max_steer_rate · cycle / lsb⌋' + 1
 *     S_raw = min(R_raw, ⌊max_lat_jerk · cycle · g(v) / lsb⌋')
 *     U = 0 if (over and L + K·v² <= f·L) else S_raw
 *     up = R_raw if s < 0 else U,   down = R_raw if s > 0 else U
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
 * Below this fraction of L, L + K·v² (an oversteering car at or above 0.8× its critical speed,
 * where its steady-state yaw gain is 2.8 times the kinematic one) bounds no angle.
 */
#define SAFETY_STEADY_STATE_MIN_FRACTION 0.36f

/**
 * g(v) = (L + max(K, 0)·v²)/v², rad of δ per m/s² of lateral acceleration that bounds the steps
 * (+∞ at v = 0, max(K, 0) for a non-finite v). O(1).
 */
float safety_rad_per_lat_accel(const safety_limits_t *lim, float vx_m_s);

/**
 * Whether the steady state bounds the angle at vx_m_s: L + K·v² > SAFETY_STEADY_STATE_MIN_FRACTION·L
 * (always for K >= 0; for K < 0 below 0.8× the critical speed); true for a non-finite v. O(1).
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
