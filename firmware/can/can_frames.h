/*
 * can_frames.h — latctl CAN frames <-> SI values, on top of the codec that cantools generates
 * from dbc/latctl.dbc at build time (build/gen/latctl.{c,h}: no bit position is written by
 * hand). This layer adds what cantools does not: the DLC and CHECKSUM checks, the per-signal
 * DBC range check on receive, rounding/saturation on send, and COUNTER/CHECKSUM filling.
 * The COUNTER sequence of a stream is checked by the caller with can_counter.h.
 *
 * Units: SI (m/s, rad/s, rad, m); positions in integer millimetres of the local ENU map frame
 * (the raw POSE_XY value; exact). Angles counter-clockwise positive; steering positive = left.
 * All functions are pure, re-entrant, O(1) (one unpack/pack and one 9-byte CRC), no allocation.
 */
#ifndef CAN_FRAMES_H
#define CAN_FRAMES_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#include "can_checksum.h"

/** What a decode or encode found. Checks run in this order; the first failure is reported. */
typedef enum {
    CAN_FRAME_OK = 0,
    CAN_FRAME_UNKNOWN_ID = 1,   /**< not an input ID of the DBC (decode only) */
    CAN_FRAME_BAD_DLC = 2,      /**< payload length != CAN_FRAME_DLC (decode only) */
    CAN_FRAME_BAD_CHECKSUM = 3, /**< CHECKSUM byte != CRC-8 over ID and payload (decode only) */
    CAN_FRAME_OUT_OF_RANGE = 4  /**< a signal outside its DBC [min|max], or non-finite (encode) */
} can_frame_status_t;

/** A static name for logs: "OK", "UNKNOWN_ID", "BAD_DLC", "BAD_CHECKSUM", "OUT_OF_RANGE". */
const char *can_frame_status_name(can_frame_status_t status);

/* ------------------------------------------------------------------ inputs (VEHICLE -> LATCTL) */

/** The input messages. The vehicle sends them in the order VEHICLE_SPEED, YAW_RATE,
 * STEERING_STATUS, ADAS_REQUEST, POSE_XY, POSE_HEADING; the numbering is the DBC's ID order. */
typedef enum {
    CAN_INPUT_VEHICLE_SPEED = 0,
    CAN_INPUT_YAW_RATE = 1,
    CAN_INPUT_POSE_XY = 2,
    CAN_INPUT_POSE_HEADING = 3,  /**< closes the sample */
    CAN_INPUT_STEERING_STATUS = 4, /**< latest value: the EPS's angle, driver torque, state */
    CAN_INPUT_ADAS_REQUEST = 5,  /**< latest value: the driver's ENGAGE switch */
    CAN_INPUT_KINDS = 6
} can_input_kind_t;

typedef struct {
    float vx_m_s; /**< body x, forward positive, DBC range -10..70 */
    float vy_m_s; /**< body y, left positive, -20..20 */
} can_vehicle_speed_t;

typedef struct {
    float yaw_rate_rad_s; /**< CCW positive, -2.5..2.5 */
} can_yaw_rate_t;

typedef struct {
    int32_t x_mm; /**< map east, mm, -33 554 432..33 554 431 */
    int32_t y_mm; /**< map north, mm, same range */
} can_pose_xy_t;

typedef struct {
    float heading_rad; /**< CCW from +x (east), -3.1416..3.1416 */
} can_pose_heading_t;

/** STEERING_STATUS.EPS_STATE values (the DBC VAL_ table). */
typedef enum {
    CAN_EPS_NOT_READY = 0,
    CAN_EPS_READY = 1,
    CAN_EPS_ACTIVE = 2,
    CAN_EPS_TEMP_FAULT = 3,
    CAN_EPS_PERM_FAULT = 4
} can_eps_state_t;

typedef struct {
    float road_wheel_angle_rad; /**< measured front-wheel δ, positive = left, -0.8..0.8 */
    float driver_torque_nm;     /**< at the steering wheel, CCW positive, -50..50 */
    can_eps_state_t eps_state;  /**< 0..4 (5..7 are out of range) */
} can_steering_status_t;

typedef struct {
    bool engage; /**< ENGAGE = 1: the driver has switched lateral control on */
} can_adas_request_t;

/** One decoded input frame. */
typedef struct {
    can_input_kind_t kind;  /**< set unless UNKNOWN_ID */
    uint8_t counter;        /**< COUNTER, 0..15; set when the checksum passed (OK, OUT_OF_RANGE) */
    const char *bad_signal; /**< OUT_OF_RANGE: DBC name of the first signal out of range
                                 (static string); NULL otherwise */
    union {
        can_vehicle_speed_t vehicle_speed;
        can_yaw_rate_t yaw_rate;
        can_pose_xy_t pose_xy;
        can_pose_heading_t pose_heading;
        can_steering_status_t steering_status;
        can_adas_request_t adas_request;
    } u; /**< the member named by kind; set for OK and OUT_OF_RANGE (the value as received,
              so a log can print it); it must not be used unless OK */
} can_input_frame_t;

/**
 * Decode one received frame. `can_id` is the bare 11-bit ID (a SocketCAN id with
 * CAN_EFF/RTR/ERR flags set is UNKNOWN_ID); `data` holds `len` payload bytes (may be NULL when
 * len is 0). Checks, in order: ID, len == 8, CHECKSUM, then every data signal against its DBC
 * range (COUNTER is not judged here: feed out->counter to can_counter_rx_check). `out` is
 * always written (zeroed first). Returns CAN_FRAME_OK only when the values may be used.
 */
can_frame_status_t can_frame_decode_input(uint32_t can_id, const uint8_t *data, size_t len,
                                          can_input_frame_t *out);

/** The 11-bit frame ID of an input kind (for CAN_RAW_FILTER), 0 for CAN_INPUT_KINDS. */
uint32_t can_input_frame_id(can_input_kind_t kind);

/** The DBC message name of an input kind ("VEHICLE_SPEED", ...), "?" for CAN_INPUT_KINDS. */
const char *can_input_name(can_input_kind_t kind);

/* ----------------------------------------------------------------- outputs (LATCTL -> VEHICLE) */

/** Frame IDs of the outputs (the generated LATCTL_*_FRAME_ID values). */
extern const uint32_t can_steering_cmd_frame_id;
extern const uint32_t can_latctl_status_frame_id;
extern const uint32_t can_latctl_engage_status_frame_id;

/** STEER_ANGLE's resolution, rad (the DBC factor, read off the generated decode). */
double can_steer_angle_lsb_rad(void);

/**
 * The raw STEER_ANGLE (units of can_steer_angle_lsb_rad) an angle encodes to: rounded to the
 * nearest step. Returns CAN_FRAME_OUT_OF_RANGE (raw untouched) for a non-finite angle or one
 * that does not round into the DBC range, as can_frame_encode_steering_cmd would.
 */
can_frame_status_t can_steer_angle_to_raw(float angle_rad, int32_t *raw);

/** The angle a raw STEER_ANGLE stands for, rad. */
double can_steer_angle_from_raw(int32_t raw);

typedef struct {
    float steer_angle_rad; /**< front-wheel δ, positive = left, finite, -0.8..0.8 */
    bool active;           /**< true = apply the angle */
} can_steering_cmd_t;

/** LATCTL_STATUS.STATE values (the DBC VAL_ table). */
typedef enum {
    CAN_STATE_INIT = 0,
    CAN_STATE_READY = 1,
    CAN_STATE_ACTIVE = 2,
    CAN_STATE_FAULT = 3
} can_latctl_state_t;

typedef struct {
    can_latctl_state_t state;
    uint16_t faults;         /**< FAULTS bitmask (bit numbers in firmware/app/fault_bits.h) */
    float lat_error_m;       /**< e_d; saturated to -32.767..32.767; NaN is sent as 0 */
    float heading_error_rad; /**< e_φ; saturated to -3.1416..3.1416; NaN is sent as 0 */
} can_latctl_status_t;

/**
 * Fill `out` (8 bytes) with STEERING_CMD: the angle rounded to the nearest 1e-4 rad, ACTIVE,
 * COUNTER = counter & 15, CHECKSUM. An angle is in range when it rounds into -0.8..0.8 (so the
 * float 0.8f is). A non-finite or out-of-range angle is never saturated
 * (a command is sent as asked or not at all): returns CAN_FRAME_OUT_OF_RANGE and leaves `out`
 * unchanged; the caller then sends ACTIVE = 0 with an angle it knows to be valid.
 */
can_frame_status_t can_frame_encode_steering_cmd(const can_steering_cmd_t *cmd, uint8_t counter,
                                                 uint8_t out[CAN_FRAME_DLC]);

/**
 * Fill `out` (8 bytes) with STEERING_CMD carrying exactly the raw angle `raw` (what the safety
 * envelope checked), ACTIVE, COUNTER = counter & 15, CHECKSUM. Returns CAN_FRAME_OUT_OF_RANGE
 * (out unchanged) when raw is outside the DBC range (±8000 steps of 1e-4 rad).
 */
can_frame_status_t can_frame_encode_steering_cmd_raw(int32_t raw, bool active, uint8_t counter,
                                                     uint8_t out[CAN_FRAME_DLC]);

/**
 * Fill `out` (8 bytes) with LATCTL_STATUS: errors rounded to the resolution and saturated to
 * the DBC range (telemetry must always go out), COUNTER = counter & 15, CHECKSUM. Returns
 * CAN_FRAME_OUT_OF_RANGE (out unchanged) only for a state outside the VAL_ table.
 */
can_frame_status_t can_frame_encode_latctl_status(const can_latctl_status_t *status,
                                                  uint8_t counter, uint8_t out[CAN_FRAME_DLC]);

/** LATCTL_ENGAGE_STATUS.INACTIVE_REASON values (the DBC VAL_ table, in reporting order). */
typedef enum {
    CAN_REASON_NONE = 0, /**< ACTIVE */
    CAN_REASON_INIT = 1,
    CAN_REASON_EPS_PERM_FAULT = 2,
    CAN_REASON_EPS_TEMP_FAULT = 3,
    CAN_REASON_ACTUATOR_MISMATCH = 4,
    CAN_REASON_FAULT = 5,
    CAN_REASON_NOT_ENGAGED = 6,
    CAN_REASON_EPS_NOT_READY = 7,
    CAN_REASON_DRIVER_OVERRIDE = 8,
    CAN_REASON_DRIVER_RELEASE = 9,
    CAN_REASON_ENGAGE_HOLD = 10,
    CAN_REASON_BELOW_ENGAGE_SPEED = 11,
    CAN_REASON_ERROR_TOO_LARGE = 12,
} can_inactive_reason_t;

typedef struct {
    can_inactive_reason_t reason;
    bool envelope_clamp;          /**< this cycle's STEERING_CMD was clamped */
    uint32_t envelope_clamp_count; /**< since start; sent saturated at 65535 */
    float engage_blend;           /**< α, saturated to 0..1 (NaN sent as 0) */
    float actuator_residual_rad;  /**< saturated to ±3.2767 (NaN sent as 0) */
} can_latctl_engage_status_t;

/**
 * Fill `out` (8 bytes) with LATCTL_ENGAGE_STATUS: values rounded and saturated to their DBC
 * ranges (telemetry always goes out), COUNTER = counter & 15, CHECKSUM. Returns
 * CAN_FRAME_OUT_OF_RANGE (out unchanged) only for a reason outside the VAL_ table.
 */
can_frame_status_t can_frame_encode_latctl_engage_status(const can_latctl_engage_status_t *st,
                                                         uint8_t counter,
                                                         uint8_t out[CAN_FRAME_DLC]);

#endif /* CAN_FRAMES_H */
