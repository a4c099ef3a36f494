/*
 * can_frames.c — typed decode of the input frames and encode of the output frames, on the
 * generated codec (see can_frames.h). Bit layout and scaling come only from build/gen/latctl.h;
 * ranges come from its *_is_in_range functions (receive) and latctl_limits.h (send).
 */
#include "can_frames.h"

#include <math.h>
#include <string.h>

#include "latctl.h"
#include "latctl_limits.h"

/* Every latctl message is one classic CAN frame of CAN_FRAME_DLC bytes: decode checks the length
 * once, and the generated pack/unpack, which fail only on a buffer shorter than the message,
 * cannot fail on the CAN_FRAME_DLC-byte buffers they are given here. */
_Static_assert(LATCTL_VEHICLE_SPEED_LENGTH == CAN_FRAME_DLC, "VEHICLE_SPEED is one 8-byte frame");
_Static_assert(LATCTL_YAW_RATE_LENGTH == CAN_FRAME_DLC, "YAW_RATE is one 8-byte frame");
_Static_assert(LATCTL_POSE_XY_LENGTH == CAN_FRAME_DLC, "POSE_XY is one 8-byte frame");
_Static_assert(LATCTL_POSE_HEADING_LENGTH == CAN_FRAME_DLC, "POSE_HEADING is one 8-byte frame");
_Static_assert(LATCTL_STEERING_STATUS_LENGTH == CAN_FRAME_DLC,
               "STEERING_STATUS is one 8-byte frame");
_Static_assert(LATCTL_ADAS_REQUEST_LENGTH == CAN_FRAME_DLC, "ADAS_REQUEST is one 8-byte frame");
_Static_assert(LATCTL_STEERING_CMD_LENGTH == CAN_FRAME_DLC, "STEERING_CMD is one 8-byte frame");
_Static_assert(LATCTL_LATCTL_STATUS_LENGTH == CAN_FRAME_DLC, "LATCTL_STATUS is one 8-byte frame");
_Static_assert(LATCTL_LATCTL_ENGAGE_STATUS_LENGTH == CAN_FRAME_DLC,
               "LATCTL_ENGAGE_STATUS is one 8-byte frame");

/* The number of input kinds, as the type of the table index. */
#define N_INPUTS ((size_t)CAN_INPUT_KINDS)

const uint32_t can_steering_cmd_frame_id = LATCTL_STEERING_CMD_FRAME_ID;
const uint32_t can_latctl_status_frame_id = LATCTL_LATCTL_STATUS_FRAME_ID;
const uint32_t can_latctl_engage_status_frame_id = LATCTL_LATCTL_ENGAGE_STATUS_FRAME_ID;

static can_frame_status_t out_of_range(can_input_frame_t *out, const char *signal)
{
    out->bad_signal = signal;
    return CAN_FRAME_OUT_OF_RANGE;
}

/* The DBC's POSE_XY resolution is 1 mm, so metres * 1000 is an integer: rounding only undoes
 * the binary representation of the factor 0.001. */
static int32_t metres_to_mm(double metres)
{
    return (int32_t)lround(metres * 1000.0);
}

static can_frame_status_t decode_vehicle_speed(const uint8_t *data, can_input_frame_t *out)
{
    struct latctl_vehicle_speed_t m;
    (void)latctl_vehicle_speed_unpack(&m, data, CAN_FRAME_DLC);
    out->counter = m.counter;
    out->u.vehicle_speed.vx_m_s = (float)latctl_vehicle_speed_vx_decode(m.vx);
    out->u.vehicle_speed.vy_m_s = (float)latctl_vehicle_speed_vy_decode(m.vy);
    if (!latctl_vehicle_speed_vx_is_in_range(m.vx)) {
        return out_of_range(out, LATCTL_VEHICLE_SPEED_VX_NAME);
    }
    if (!latctl_vehicle_speed_vy_is_in_range(m.vy)) {
        return out_of_range(out, LATCTL_VEHICLE_SPEED_VY_NAME);
    }
    return CAN_FRAME_OK;
}

static can_frame_status_t decode_yaw_rate(const uint8_t *data, can_input_frame_t *out)
{
    struct latctl_yaw_rate_t m;
    (void)latctl_yaw_rate_unpack(&m, data, CAN_FRAME_DLC);
    out->counter = m.counter;
    out->u.yaw_rate.yaw_rate_rad_s = (float)latctl_yaw_rate_yaw_rate_decode(m.yaw_rate);
    if (!latctl_yaw_rate_yaw_rate_is_in_range(m.yaw_rate)) {
        return out_of_range(out, LATCTL_YAW_RATE_YAW_RATE_NAME);
    }
    return CAN_FRAME_OK;
}

static can_frame_status_t decode_pose_xy(const uint8_t *data, can_input_frame_t *out)
{
    struct latctl_pose_xy_t m;
    (void)latctl_pose_xy_unpack(&m, data, CAN_FRAME_DLC);
    out->counter = m.counter;
    out->u.pose_xy.x_mm = metres_to_mm(latctl_pose_xy_x_decode(m.x));
    out->u.pose_xy.y_mm = metres_to_mm(latctl_pose_xy_y_decode(m.y));
    /* X and Y span their whole 26-bit fields in the DBC: no raw value is out of range, so there
     * is no range check to make (tests/python/test_dbc_codec.py holds the DBC to that) */
    return CAN_FRAME_OK;
}

static can_frame_status_t decode_pose_heading(const uint8_t *data, can_input_frame_t *out)
{
    struct latctl_pose_heading_t m;
    (void)latctl_pose_heading_unpack(&m, data, CAN_FRAME_DLC);
    out->counter = m.counter;
    out->u.pose_heading.heading_rad = (float)latctl_pose_heading_heading_decode(m.heading);
    if (!latctl_pose_heading_heading_is_in_range(m.heading)) {
        return out_of_range(out, LATCTL_POSE_HEADING_HEADING_NAME);
    }
    return CAN_FRAME_OK;
}

static can_frame_status_t decode_steering_status(const uint8_t *data, can_input_frame_t *out)
{
    struct latctl_steering_status_t m;
    (void)latctl_steering_status_unpack(&m, data, CAN_FRAME_DLC);
    out->counter = m.counter;
    can_steering_status_t *st = &out->u.steering_status;
    st->road_wheel_angle_rad =
        (float)latctl_steering_status_road_wheel_angle_decode(m.road_wheel_angle);
    st->driver_torque_nm = (float)latctl_steering_status_driver_torque_decode(m.driver_torque);
    st->eps_state = (can_eps_state_t)m.eps_state;
    if (!latctl_steering_status_road_wheel_angle_is_in_range(m.road_wheel_angle)) {
        return out_of_range(out, LATCTL_STEERING_STATUS_ROAD_WHEEL_ANGLE_NAME);
    }
    if (!latctl_steering_status_driver_torque_is_in_range(m.driver_torque)) {
        return out_of_range(out, LATCTL_STEERING_STATUS_DRIVER_TORQUE_NAME);
    }
    if (!latctl_steering_status_eps_state_is_in_range(m.eps_state)) {
        return out_of_range(out, LATCTL_STEERING_STATUS_EPS_STATE_NAME);
    }
    return CAN_FRAME_OK;
}

static can_frame_status_t decode_adas_request(const uint8_t *data, can_input_frame_t *out)
{
    struct latctl_adas_request_t m;
    (void)latctl_adas_request_unpack(&m, data, CAN_FRAME_DLC);
    out->counter = m.counter;
    out->u.adas_request.engage = m.engage == LATCTL_ADAS_REQUEST_ENGAGE_ON_CHOICE;
    /* a 1-bit field cannot leave [0|1]: no range check to make (test_dbc_codec.py, as for X) */
    return CAN_FRAME_OK;
}

/* One row per input message, indexed by can_input_kind_t. */
static const struct {
    uint32_t id;
    const char *name;
    can_frame_status_t (*decode)(const uint8_t *data, can_input_frame_t *out);
} inputs[CAN_INPUT_KINDS] = {
    [CAN_INPUT_VEHICLE_SPEED] = {LATCTL_VEHICLE_SPEED_FRAME_ID, LATCTL_VEHICLE_SPEED_NAME,
                                 decode_vehicle_speed},
    [CAN_INPUT_YAW_RATE] = {LATCTL_YAW_RATE_FRAME_ID, LATCTL_YAW_RATE_NAME, decode_yaw_rate},
    [CAN_INPUT_POSE_XY] = {LATCTL_POSE_XY_FRAME_ID, LATCTL_POSE_XY_NAME, decode_pose_xy},
    [CAN_INPUT_POSE_HEADING] = {LATCTL_POSE_HEADING_FRAME_ID, LATCTL_POSE_HEADING_NAME,
                                decode_pose_heading},
    [CAN_INPUT_STEERING_STATUS] = {LATCTL_STEERING_STATUS_FRAME_ID, LATCTL_STEERING_STATUS_NAME,
                                   decode_steering_status},
    [CAN_INPUT_ADAS_REQUEST] = {LATCTL_ADAS_REQUEST_FRAME_ID, LATCTL_ADAS_REQUEST_NAME,
                                decode_adas_request},
};

can_frame_status_t can_frame_decode_input(uint32_t can_id, const uint8_t *data, size_t len,
                                          can_input_frame_t *out)
{
    (void)memset(out, 0, sizeof *out);
    size_t kind = 0;
    while (kind < N_INPUTS && inputs[kind].id != can_id) {
        kind++;
    }
    if (kind == N_INPUTS) {
        return CAN_FRAME_UNKNOWN_ID;
    }
    out->kind = (can_input_kind_t)kind;
    if (len != CAN_FRAME_DLC || data == NULL) {
        return CAN_FRAME_BAD_DLC;
    }
    if (!can_checksum_matches(can_id, data)) {
        return CAN_FRAME_BAD_CHECKSUM;
    }
    return inputs[kind].decode(data, out);
}

uint32_t can_input_frame_id(can_input_kind_t kind)
{
    return (size_t)kind < N_INPUTS ? inputs[kind].id : 0u;
}

const char *can_input_name(can_input_kind_t kind)
{
    return (size_t)kind < N_INPUTS ? inputs[kind].name : "?";
}

const char *can_frame_status_name(can_frame_status_t status)
{
    switch (status) {
    case CAN_FRAME_OK:
        return "OK";
    case CAN_FRAME_UNKNOWN_ID:
        return "UNKNOWN_ID";
    case CAN_FRAME_BAD_DLC:
        return "BAD_DLC";
    case CAN_FRAME_BAD_CHECKSUM:
        return "BAD_CHECKSUM";
    case CAN_FRAME_OUT_OF_RANGE:
        return "OUT_OF_RANGE";
    default: /* not a status */
        return "?";
    }
}

/*
 * The generated *_encode functions truncate toward zero; moving the value half a step away
 * from the raw zero first makes them round to nearest. The step and zero are read off the
 * generated decode (raw 1 and raw 0), so no factor is restated here.
 */
static double to_nearest_step(double value, double phys_of_raw0, double phys_of_raw1)
{
    return value + copysign(0.5 * (phys_of_raw1 - phys_of_raw0), value - phys_of_raw0);
}

/* Clamp to [lo, hi]; NaN becomes 0 (a status field must always carry a number). */
static double saturate(double value, double lo, double hi)
{
    if (isnan(value)) {
        return 0.0;
    }
    return value < lo ? lo : (value > hi ? hi : value);
}

double can_steer_angle_lsb_rad(void)
{
    return latctl_steering_cmd_steer_angle_decode(1) - latctl_steering_cmd_steer_angle_decode(0);
}

double can_steer_angle_from_raw(int32_t raw)
{
    return latctl_steering_cmd_steer_angle_decode((int16_t)raw);
}

can_frame_status_t can_steer_angle_to_raw(float angle_rad, int32_t *raw)
{
    const double angle = (double)angle_rad;
    const double raw0 = latctl_steering_cmd_steer_angle_decode(0);
    const double raw1 = latctl_steering_cmd_steer_angle_decode(1);
    const double step = raw1 - raw0;
    /* Within one step of the range the encoder cannot overflow its raw type; whether the
     * rounded raw value is in range decides (so 0.8f, a hair above 0.8, is sent as 0.8). */
    if (!isfinite(angle) || angle < LATCTL_STEERING_CMD_STEER_ANGLE_MIN - step ||
        angle > LATCTL_STEERING_CMD_STEER_ANGLE_MAX + step) {
        return CAN_FRAME_OUT_OF_RANGE;
    }
    const int16_t r = latctl_steering_cmd_steer_angle_encode(to_nearest_step(angle, raw0, raw1));
    if (!latctl_steering_cmd_steer_angle_is_in_range(r)) {
        return CAN_FRAME_OUT_OF_RANGE;
    }
    *raw = r;
    return CAN_FRAME_OK;
}

can_frame_status_t can_frame_encode_steering_cmd_raw(int32_t raw, bool active, uint8_t counter,
                                                     uint8_t out[CAN_FRAME_DLC])
{
    if (raw < INT16_MIN || raw > INT16_MAX ||
        !latctl_steering_cmd_steer_angle_is_in_range((int16_t)raw)) {
        return CAN_FRAME_OUT_OF_RANGE;
    }
    struct latctl_steering_cmd_t m;
    (void)latctl_steering_cmd_init(&m);
    m.steer_angle = (int16_t)raw;
    m.active = active ? LATCTL_STEERING_CMD_ACTIVE_ACTIVE_CHOICE
                      : LATCTL_STEERING_CMD_ACTIVE_INACTIVE_CHOICE;
    m.counter = (uint8_t)(counter & 0x0Fu);
    uint8_t frame[CAN_FRAME_DLC];
    (void)latctl_steering_cmd_pack(frame, &m, sizeof frame);
    /* Pack again with the CRC of the first pass (which leaves out the checksum byte, zero from
     * the init): the checksum goes wherever the DBC puts it. */
    m.checksum = can_checksum_compute(can_steering_cmd_frame_id, frame);
    (void)latctl_steering_cmd_pack(frame, &m, sizeof frame);
    (void)memcpy(out, frame, sizeof frame);
    return CAN_FRAME_OK;
}

can_frame_status_t can_frame_encode_steering_cmd(const can_steering_cmd_t *cmd, uint8_t counter,
                                                 uint8_t out[CAN_FRAME_DLC])
{
    int32_t raw = 0;
    const can_frame_status_t st = can_steer_angle_to_raw(cmd->steer_angle_rad, &raw);
    if (st != CAN_FRAME_OK) {
        return st;
    }
    return can_frame_encode_steering_cmd_raw(raw, cmd->active, counter, out);
}

can_frame_status_t can_frame_encode_latctl_status(const can_latctl_status_t *status,
                                                  uint8_t counter, uint8_t out[CAN_FRAME_DLC])
{
    const unsigned state = (unsigned)status->state;
    if (state > 0xFFu || !latctl_latctl_status_state_is_in_range((uint8_t)state)) {
        return CAN_FRAME_OUT_OF_RANGE;
    }
    const double lat_error = saturate((double)status->lat_error_m, LATCTL_LATCTL_STATUS_LAT_ERROR_MIN,
                                      LATCTL_LATCTL_STATUS_LAT_ERROR_MAX);
    const double heading_error =
        saturate((double)status->heading_error_rad, LATCTL_LATCTL_STATUS_HEADING_ERROR_MIN,
                 LATCTL_LATCTL_STATUS_HEADING_ERROR_MAX);
    struct latctl_latctl_status_t m;
    (void)latctl_latctl_status_init(&m);
    m.state = (uint8_t)state;
    m.faults = status->faults;
    m.lat_error = latctl_latctl_status_lat_error_encode(
        to_nearest_step(lat_error, latctl_latctl_status_lat_error_decode(0),
                        latctl_latctl_status_lat_error_decode(1)));
    m.heading_error = latctl_latctl_status_heading_error_encode(
        to_nearest_step(heading_error, latctl_latctl_status_heading_error_decode(0),
                        latctl_latctl_status_heading_error_decode(1)));
    m.counter = (uint8_t)(counter & 0x0Fu);
    uint8_t frame[CAN_FRAME_DLC];
    (void)latctl_latctl_status_pack(frame, &m, sizeof frame);
    m.checksum = can_checksum_compute(can_latctl_status_frame_id, frame);
    (void)latctl_latctl_status_pack(frame, &m, sizeof frame);
    (void)memcpy(out, frame, sizeof frame);
    return CAN_FRAME_OK;
}

can_frame_status_t can_frame_encode_latctl_engage_status(const can_latctl_engage_status_t *st,
                                                         uint8_t counter,
                                                         uint8_t out[CAN_FRAME_DLC])
{
    const unsigned reason = (unsigned)st->reason;
    if (reason > 0xFFu ||
        !latctl_latctl_engage_status_inactive_reason_is_in_range((uint8_t)reason)) {
        return CAN_FRAME_OUT_OF_RANGE;
    }
    const double blend = saturate((double)st->engage_blend,
                                  LATCTL_LATCTL_ENGAGE_STATUS_ENGAGE_BLEND_MIN,
                                  LATCTL_LATCTL_ENGAGE_STATUS_ENGAGE_BLEND_MAX);
    const double residual = saturate((double)st->actuator_residual_rad,
                                     LATCTL_LATCTL_ENGAGE_STATUS_ACTUATOR_RESIDUAL_MIN,
                                     LATCTL_LATCTL_ENGAGE_STATUS_ACTUATOR_RESIDUAL_MAX);
    struct latctl_latctl_engage_status_t m;
    (void)latctl_latctl_engage_status_init(&m);
    m.inactive_reason = (uint8_t)reason;
    m.envelope_clamp = st->envelope_clamp ? 1u : 0u;
    m.envelope_clamp_count =
        st->envelope_clamp_count > UINT16_MAX ? UINT16_MAX : (uint16_t)st->envelope_clamp_count;
    m.engage_blend = latctl_latctl_engage_status_engage_blend_encode(
        to_nearest_step(blend, latctl_latctl_engage_status_engage_blend_decode(0),
                        latctl_latctl_engage_status_engage_blend_decode(1)));
    m.actuator_residual = latctl_latctl_engage_status_actuator_residual_encode(
        to_nearest_step(residual, latctl_latctl_engage_status_actuator_residual_decode(0),
                        latctl_latctl_engage_status_actuator_residual_decode(1)));
    m.counter = (uint8_t)(counter & 0x0Fu);
    uint8_t frame[CAN_FRAME_DLC];
    (void)latctl_latctl_engage_status_pack(frame, &m, sizeof frame);
    m.checksum = can_checksum_compute(can_latctl_engage_status_frame_id, frame);
    (void)latctl_latctl_engage_status_pack(frame, &m, sizeof frame);
    (void)memcpy(out, frame, sizeof frame);
    return CAN_FRAME_OK;
}
