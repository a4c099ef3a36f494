/*
 * latq_types.h — the fixed-point (Q) member of the core family: its number formats and the
 * types that cross its border.
 *
 * The lat_ functions (firmware/core/) compute in float32; the latq_ functions here compute the
 * same cycle in integers only. They take the same inputs (lat_state_t with its int32-mm pose,
 * lat_vehicle_t, a float32 trajectory and gain table) and set the same flags (lat_types.h), but
 * the vehicle, table and trajectory are converted ONCE into the Q structs below (latq_vehicle.h,
 * latq_table.h, latq_traj.h: start-up and trajectory acceptance, the only places that may use
 * float arithmetic); latq_cycle_run (latq_cycle.h) is integer arithmetic only, so a Cortex-M0
 * without an FPU runs it without a soft-float library.
 *
 * Q formats: a value v is stored as the integer round(v · 2^FRAC) in an int32 unless said
 * otherwise. Each quantity has one format, named here and in every field's comment.
 *
 *   quantity                          unit     FRAC  range (int32)     lsb
 *   positions, e_d, e_s               m        16    ±32 768 m         15.3 µm
 *     (local-frame positions: ±16 384 m, LATQ_POS_LIMIT, so that a difference fits an int32)
 *   vx, vy, ė_d, ṡ, table speeds      m/s      20    ±2 048 m/s        0.95 µm/s
 *   φ̇, ė_φ, max steer rate            rad/s    24    ±128 rad/s        6.0e-8 rad/s
 *   preview time, dt                  s        24    ±128 s            6.0e-8 s
 *   κ, k_r                            1/m      28    ±8 1/m            3.7e-9 1/m
 *   sin, cos, cell fraction, 1 − κ·e_d  —      30    ±2                9.3e-10
 *   e_φ (as used in K·e)              rad      29    ±4 rad            1.9e-9 rad
 *   gains k1..k4 (rad/m, rad·s/m,     …        24    ±128              6.0e-8
 *     rad/rad, rad·s/rad)
 *   δ, δ_f, δ before limits,          rad      24    ±128 rad          6.0e-8 rad
 *     max steer
 *   lengths in the feedforward        m        24    ±128 m            6.0e-8 m
 *   understeer coefficients           s²/m     34    ±0.125 s²/m       5.8e-11 s²/m
 *   understeer gradient per length    s²/m²    34    ±0.125 s²/m²      5.8e-11 s²/m²
 *   the car's lag per vx², A          s²/m     32    ±0.5 s²/m         2.3e-10 s²/m
 *   1 + K·vx²/L                       —        24    ±128              6.0e-8
 *   vx² in the feedforward            m²/s²    16    ±32 768 (|vx| < 181 m/s)
 *   headings φ, θ, θ_r, e_φ           BAM      —     uint32, 2^32 = one turn (lsb 1.46e-9 rad);
 *                                                    wrapping is the integer overflow itself
 *   the dare-actuator law's angles:   rad      28    ±8 rad            3.7e-9 rad
 *     command history, δ̂, δ_ss, u,
 *     Δu, measured angle, rate step
 *     (finer than δ's Q24: u sums Δu every cycle, so its rounding must stay below float32's)
 *   blend α, actuator φ, g0, g1        —       30    [0, 1]            9.3e-10
 *   path length s of a point,          m       16    uint32, < 65 536 m
 *     preview distance vx·(D + τ) + the car's lead
 *   actuator latency D + τ            s        24    < 128 s
 *
 * Overflow: every operation whose result can leave its format saturates to the format's end
 * and counts one saturation (latq_result_t.saturations); on realistic inputs (|e_d| < 100 m,
 * |vx| < 100 m/s, |κ| < 1/m, |δ before limits| < 128 rad) none happens, and tests assert that.
 * Inputs outside a format (e.g. |vx| ≥ 2048 m/s, a pose ≥ 16.4 km from the trajectory origin,
 * where the float core stops being exact to 1 mm too) are refused with LAT_FLAG_BAD_INPUT
 * rather than saturated.
 */
#ifndef LATQ_TYPES_H
#define LATQ_TYPES_H

#include <stdbool.h>
#include <stdint.h>

#include "lat_types.h"

#define LATQ_POS_FRAC 16
#define LATQ_SPEED_FRAC 20
#define LATQ_RATE_FRAC 24
#define LATQ_TIME_FRAC 24
#define LATQ_KAPPA_FRAC 28
#define LATQ_UNIT_FRAC 30
#define LATQ_RAD_FRAC 29
#define LATQ_GAIN_FRAC 24
#define LATQ_DELTA_FRAC 24
#define LATQ_LENGTH_FRAC 24
#define LATQ_US_FRAC 34
#define LATQ_VX2_FRAC 16
#define LATQ_LEAD_FRAC 32  /**< the car's lag per vx², s²/m (lat_target.h's A) */
#define LATQ_RATIO_FRAC 24 /**< a ratio such as 1 + K·vx²/L */
#define LATQ_ANGLE_FRAC 28

/** 1.0 in the formats used as constants (written out: MISRA C 10.1 wants no shift of a signed
 *  value; test_fixed.c checks each against 2^FRAC) */
#define LATQ_ONE_Q24 16777216   /**< GAIN, DELTA, RATE and RATIO_FRAC */
#define LATQ_ONE_Q29 536870912  /**< LATQ_RAD_FRAC */
#define LATQ_ONE_Q30 1073741824 /**< LATQ_UNIT_FRAC */

/** |local-frame position| < 2^30 in Q16 (16 384 m): any two differ by less than 2^31. */
#define LATQ_POS_LIMIT LATQ_ONE_Q30

/** A heading as a binary angle: 2^32 units per turn, so sums and differences wrap for free. */
typedef uint32_t latq_bam_t;

/** Vehicle and controller parameters in Q formats (made once by latq_vehicle_init). */
typedef struct {
    int32_t max_steer_q24;        /**< |δ| limit, rad */
    int32_t max_steer_rate_q24;   /**< |δ̇| limit, rad/s */
    int32_t preview_time_q24;     /**< prediction horizon, s, ≥ 0 */
    int32_t engage_speed_q20;     /**< below this the output is held, m/s */
    int32_t wheelbase_q24;        /**< a + b, m */
    int32_t b_q24;                /**< CoG to rear axle, m */
    int32_t us_b_cf_q34;          /**< (m/(a+b))·(b/cf), s²/m */
    int32_t us_a_cr_q34;          /**< (m/(a+b))·(a/cr), s²/m */
    int32_t lead_lag_q32;         /**< the car's lag per vx², A of lat_target.h, s²/m */
    int32_t k_per_length_q34;     /**< K/(a+b), the understeer gradient per length, s²/m² */
    int32_t max_fb_lat_error_q16; /**< |e_d| fed back by the dare-actuator law, m (0: none
                                       given, a dare-actuator table is then refused) */
    lat_theta_ref_t theta_ref;
} latq_vehicle_t;

/** One trajectory point in Q formats (made once from lat_traj_point_t by latq_traj_init). */
typedef struct {
    int32_t x_q16;      /**< east of the origin, m */
    int32_t y_q16;      /**< north of the origin, m */
    latq_bam_t theta;   /**< path heading */
    int32_t kappa_q28;  /**< curvature, 1/m */
    uint32_t s_q16;     /**< path length from point 0 along the chords, m */
} latq_traj_point_t;

/** A read-only view of a converted trajectory (same origin and id as the float one). */
typedef struct {
    const latq_traj_point_t *points;
    uint32_t count;      /**< ≥ 2 */
    int32_t origin_x_mm;
    int32_t origin_y_mm;
    uint32_t id;
} latq_traj_t;

/** What persists between cycles (lat_ctx_t's fields in Q). latq_cycle_reset before first use
 *  (blend = 1); the caller sets blend and the measured angle per cycle. */
typedef struct {
    uint32_t match_index;
    uint32_t traj_id;
    bool have_match;
    int32_t last_delta_q24;     /**< last output δ (after limits), rad */
    int32_t blend_q30;          /**< caller: α, clamped to [0, 2^30] */
    bool measured_valid;        /**< caller: measured_delta_q28 is fresh */
    int32_t measured_delta_q28; /**< caller: measured road-wheel angle, rad */
    int32_t act_delta_q28;      /**< δ̂ used by the last cycle, rad */
    int32_t act_pred_q28;       /**< the model's δ for the next cycle, rad */
    int32_t cmd_hist_q28[LAT_MAX_DELAY_STATES]; /**< u[k−1], u[k−2], … as sent, rad */
} latq_ctx_t;

/** Everything one cycle produced, in Q formats. */
typedef struct {
    int32_t delta_q24;           /**< output δ after limits, rad */
    int32_t delta_unlimited_q24; /**< −K·e + δ_f (dare-actuator: c_0 + Δu) before limits, rad */
    int32_t delta_ff_q24;        /**< feedforward δ_f (dare-actuator: δ_ss), rad */
    int32_t e_d_q16;             /**< lateral error, m */
    int32_t e_d_dot_q20;         /**< its rate, m/s */
    int32_t e_phi_q29;           /**< heading error, rad, in [−π, π) */
    int32_t e_phi_dot_q24;       /**< its rate, rad/s */
    int32_t k_r_q28;             /**< reference curvature, 1/m */
    int32_t k_q24[LAT_MAX_GAINS]; /**< the K used (interpolated at vx), n_gains entries */
    uint32_t n_gains;
    uint32_t preview_index;      /**< the point δ_ff's curvature came from */
    int32_t act_pred_q28;        /**< δ of this cycle as the model predicted it last cycle */
    int32_t act_delta_q28;       /**< δ̂ used this cycle */
    int32_t pred_x_q16, pred_y_q16; /**< predicted pose, local frame, m */
    latq_bam_t pred_phi;
    uint32_t match_index;
    uint32_t flags;              /**< LAT_FLAG_* of lat_types.h, same meanings */
    uint32_t saturations;        /**< operations that saturated this cycle (0 expected) */
} latq_result_t;

#endif /* LATQ_TYPES_H */
