/*
 * lat_types.h — the types that cross the core's border.
 *
 * The core (firmware/core/) knows nothing of Linux, CAN or files: the caller owns every struct
 * declared here, fills the inputs, and reads the result. Single precision only; map coordinates
 * enter as integer millimetres so that a UTM-sized position (±2 147 km) loses nothing before it
 * is moved into the trajectory's local frame.
 *
 * Conventions (SI everywhere): angles in rad, counter-clockwise positive, wrapped to (−π, π];
 * steering angle δ is the front-wheel angle, positive = left; the map frame is local ENU;
 * cornering stiffness is negative (F = C·α); speeds in m/s.
 */
#ifndef LAT_TYPES_H
#define LAT_TYPES_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

/** Error-state indices of e = [e_d, ė_d, e_φ, ė_φ]. */
enum { LAT_E_D = 0, LAT_E_D_DOT = 1, LAT_E_PHI = 2, LAT_E_PHI_DOT = 3, LAT_N_STATES = 4 };

/**
 * The actuator-augmented state of a dare-actuator table: x = [e (4), δ (1), c (n_delay)], where
 * δ is the road-wheel angle and c = [u[k−1], …, u[k−n_delay]] the commands already sent.
 * LAT_MAX_DELAY_STATES bounds n_delay (a 0.16 s EPS delay at 10 ms), LAT_MAX_GAINS the row.
 */
#define LAT_MAX_DELAY_STATES 16
#define LAT_X_DELTA 4 /**< index of δ in x (and of its gain) */
#define LAT_X_HIST 5  /**< index of c_0 = u[k−1] in x */
#define LAT_MAX_GAINS (LAT_N_STATES + 1 + LAT_MAX_DELAY_STATES)

/** How the reference heading θ_r is taken at the matched point. */
typedef enum {
    LAT_THETA_REF_SEED = 0,   /**< θ_r = θ_dmin + κ_dmin·e_s (default) */
    LAT_THETA_REF_APOLLO = 1, /**< θ_r = θ_dmin */
} lat_theta_ref_t;

/** Vehicle and controller parameters (from the vehicle file). Read-only during a cycle. */
typedef struct {
    float a_m;                  /**< CoG to front axle, > 0 */
    float b_m;                  /**< CoG to rear axle, > 0 */
    float cf_n_rad;             /**< front axle cornering stiffness, < 0 */
    float cr_n_rad;             /**< rear axle cornering stiffness, < 0 */
    float m_kg;                 /**< mass, > 0 */
    float iz_kg_m2;             /**< yaw inertia, > 0 */
    float max_steer_rad;        /**< |δ| limit, > 0 */
    float max_steer_rate_rad_s; /**< |δ̇| limit, > 0 */
    float preview_time_s;       /**< prediction horizon t_s, ≥ 0 (0 disables) */
    float engage_speed_m_s;     /**< below this the output is held, ≥ table v_min */
    lat_theta_ref_t theta_ref;
    float max_feedback_lat_error_m; /**< |e_d| fed back by a dare-actuator table, > 0 (0.3) */
} lat_vehicle_t;

/** One trajectory point in the trajectory's local frame. 16 bytes, as in shared memory. */
typedef struct {
    float x_m;       /**< east of the origin */
    float y_m;       /**< north of the origin */
    float theta_rad; /**< path heading, CCW from +x */
    float kappa_1_m; /**< path curvature, positive = turning left */
} lat_traj_point_t;

/**
 * A read-only view of a validated trajectory. The points live in the caller's memory (a snapshot
 * of shared memory in the daemon); `id` changes whenever the content changes, so the core knows
 * its search window is stale.
 */
typedef struct {
    const lat_traj_point_t *points;
    uint32_t count;     /**< ≥ 2 */
    int32_t origin_x_mm; /**< map position of the local frame's origin */
    int32_t origin_y_mm;
    uint32_t id;        /**< content identity (the shm sequence number) */
} lat_traj_t;

/** One vehicle sample: pose in the map frame plus body-frame velocities. */
typedef struct {
    int32_t x_mm;         /**< map east, mm */
    int32_t y_mm;         /**< map north, mm */
    float phi_rad;        /**< heading, CCW from +x */
    float vx_m_s;         /**< longitudinal speed (body frame); < 0 is reverse */
    float vy_m_s;         /**< lateral speed (body frame), positive = left */
    float yaw_rate_rad_s; /**< φ̇, CCW positive */
} lat_state_t;

/** Result flags (bitmask in lat_result_t.flags); exact semantics at lat_cycle_run (lat_cycle.h). */
enum {
    LAT_FLAG_BELOW_ENGAGE = 1u << 0, /**< 0 ≤ vx < engage speed: output held (not set in reverse) */
    LAT_FLAG_REVERSE = 1u << 1,      /**< vx < 0: refused, output held */
    LAT_FLAG_ANGLE_LIMIT = 1u << 2,  /**< ±max_steer clamp acted */
    LAT_FLAG_RATE_LIMIT = 1u << 3,   /**< max_steer_rate·dt limit acted */
    LAT_FLAG_FULL_SEARCH = 1u << 4,  /**< nearest point came from a full search this cycle */
    LAT_FLAG_PATH_END = 1u << 5,     /**< matched the first or last point (outside the path) */
    LAT_FLAG_CURV_GUARD = 1u << 6,   /**< 1 − κ·e_d was guarded away from zero */
    LAT_FLAG_BAD_INPUT = 1u << 7,    /**< non-finite or out-of-range input: output held */
};

/**
 * What persists between cycles. Call lat_cycle_reset before first use (it sets blend = 1; a
 * zeroed ctx has blend 0, i.e. no error feedback). The caller sets blend and the measured angle
 * before each cycle; the rest is the core's.
 */
typedef struct {
    uint32_t match_index;  /**< last matched trajectory point */
    uint32_t traj_id;      /**< id of the trajectory match_index belongs to */
    bool have_match;
    float last_delta_rad;  /**< last output δ (after limits) = cmd_hist_rad[0] */
    float blend;           /**< caller, per cycle: weight α ∈ [0, 1] of the error feedback
                                (the engage blend; dare-actuator tables only, the lecture law
                                has none); outside [0, 1] is clamped, NaN holds the output
                                (LAT_FLAG_BAD_INPUT) */
    bool measured_valid;   /**< caller, per cycle: measured_delta_rad is fresh */
    float measured_delta_rad; /**< caller: measured road-wheel angle, rad (non-finite while
                                   measured_valid holds the output, LAT_FLAG_BAD_INPUT) */
    float act_delta_rad;   /**< road-wheel angle estimate δ̂ used by the last cycle, rad */
    float act_pred_rad;    /**< the actuator model's prediction of δ at the next cycle, rad */
    float cmd_hist_rad[LAT_MAX_DELAY_STATES]; /**< u[k−1], u[k−2], … as sent (after limits) */
} lat_ctx_t;

/** Everything one cycle produced. */
typedef struct {
    float delta_rad;           /**< output δ after limits */
    float delta_unlimited_rad; /**< −K·e + δ_f (dare-actuator: c_0 + Δu) before limits */
    float delta_ff_rad;        /**< feedforward δ_f (dare-actuator: the steady-state δ_ss) */
    float e[LAT_N_STATES];     /**< e_d, ė_d, e_φ, ė_φ */
    float k_r_1_m;             /**< reference curvature */
    float k[LAT_MAX_GAINS];    /**< the K used (interpolated at vx), n_gains entries */
    uint32_t n_gains;          /**< 4 (care, dare) or 5 + n_delay (dare-actuator) */
    uint32_t preview_index;    /**< the point whose κ gave delta_ff (dare-actuator: walked
                                    ahead of match_index; else match_index) */
    float act_pred_rad;        /**< δ of this cycle as the model predicted it last cycle */
    float act_delta_rad;       /**< δ̂ used this cycle: the measured angle when one was given,
                                    else act_pred_rad */
    float pred_x_m, pred_y_m, pred_phi_rad; /**< predicted pose, local frame */
    uint32_t match_index;
    uint32_t flags;
} lat_result_t;

#endif /* LAT_TYPES_H */
