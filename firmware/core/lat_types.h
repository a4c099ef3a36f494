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

/** What persists between cycles. Zero-initialise (or call lat_cycle_reset) before first use. */
typedef struct {
    uint32_t match_index;  /**< last matched trajectory point */
    uint32_t traj_id;      /**< id of the trajectory match_index belongs to */
    bool have_match;
    float last_delta_rad;  /**< last output δ (after limits) */
} lat_ctx_t;

/** Everything one cycle produced. */
typedef struct {
    float delta_rad;           /**< output δ after limits */
    float delta_unlimited_rad; /**< −K·e + δ_f before limits */
    float delta_ff_rad;        /**< feedforward δ_f */
    float e[LAT_N_STATES];     /**< e_d, ė_d, e_φ, ė_φ */
    float k_r_1_m;             /**< reference curvature */
    float k[LAT_N_STATES];     /**< the K used (interpolated at vx) */
    float pred_x_m, pred_y_m, pred_phi_rad; /**< predicted pose, local frame */
    uint32_t match_index;
    uint32_t flags;
} lat_result_t;

#endif /* LAT_TYPES_H */
