/*
 * app_test_frames.h — input frames for the daemon's unit tests, packed by the codec that
 * cantools generates from dbc/latctl.dbc (no bit positions here) with the CHECKSUM computed by
 * the CAN layer's CRC (itself checked against crccheck in tests/python/test_crc.py), and the
 * output frames unpacked the same way. Header-only: each test includes it once.
 */
#ifndef APP_TEST_FRAMES_H
#define APP_TEST_FRAMES_H

#include <stdbool.h>
#include <stdint.h>
#include <string.h>

#include "can_checksum.h"
#include "latctl.h"

typedef struct {
    uint32_t id;
    uint8_t data[8];
    uint8_t len;
} test_frame_t;

static inline test_frame_t test_seal(uint32_t id, const uint8_t data[8], bool corrupt)
{
    test_frame_t f = {id, {0}, 8};
    memcpy(f.data, data, 8);
    f.data[CAN_CHECKSUM_BYTE] = (uint8_t)(can_checksum_compute(id, f.data) ^ (corrupt ? 0xA5 : 0));
    return f;
}

static inline test_frame_t test_vehicle_speed(double vx, double vy, uint8_t counter, bool corrupt)
{
    struct latctl_vehicle_speed_t m = {0};
    m.vx = latctl_vehicle_speed_vx_encode(vx);
    m.vy = latctl_vehicle_speed_vy_encode(vy);
    m.counter = counter;
    uint8_t d[8];
    (void)latctl_vehicle_speed_pack(d, &m, sizeof d);
    return test_seal(LATCTL_VEHICLE_SPEED_FRAME_ID, d, corrupt);
}

static inline test_frame_t test_yaw_rate(double r, uint8_t counter, bool corrupt)
{
    struct latctl_yaw_rate_t m = {0};
    m.yaw_rate = latctl_yaw_rate_yaw_rate_encode(r);
    m.counter = counter;
    uint8_t d[8];
    (void)latctl_yaw_rate_pack(d, &m, sizeof d);
    return test_seal(LATCTL_YAW_RATE_FRAME_ID, d, corrupt);
}

static inline test_frame_t test_pose_xy(double x_m, double y_m, uint8_t counter, bool corrupt)
{
    struct latctl_pose_xy_t m = {0};
    m.x = latctl_pose_xy_x_encode(x_m);
    m.y = latctl_pose_xy_y_encode(y_m);
    m.counter = counter;
    uint8_t d[8];
    (void)latctl_pose_xy_pack(d, &m, sizeof d);
    return test_seal(LATCTL_POSE_XY_FRAME_ID, d, corrupt);
}

static inline test_frame_t test_pose_heading(double h, uint8_t counter, bool corrupt)
{
    struct latctl_pose_heading_t m = {0};
    m.heading = latctl_pose_heading_heading_encode(h);
    m.counter = counter;
    uint8_t d[8];
    (void)latctl_pose_heading_pack(d, &m, sizeof d);
    return test_seal(LATCTL_POSE_HEADING_FRAME_ID, d, corrupt);
}

static inline test_frame_t test_steering_status(double angle_rad, double torque_nm, unsigned eps,
                                                uint8_t counter, bool corrupt)
{
    struct latctl_steering_status_t m = {0};
    m.road_wheel_angle = latctl_steering_status_road_wheel_angle_encode(angle_rad);
    m.driver_torque = latctl_steering_status_driver_torque_encode(torque_nm);
    m.eps_state = (uint8_t)eps;
    m.counter = counter;
    uint8_t d[8];
    (void)latctl_steering_status_pack(d, &m, sizeof d);
    return test_seal(LATCTL_STEERING_STATUS_FRAME_ID, d, corrupt);
}

static inline test_frame_t test_adas_request(bool engage, uint8_t counter, bool corrupt)
{
    struct latctl_adas_request_t m = {0};
    m.engage = engage ? 1u : 0u;
    m.counter = counter;
    uint8_t d[8];
    (void)latctl_adas_request_pack(d, &m, sizeof d);
    return test_seal(LATCTL_ADAS_REQUEST_FRAME_ID, d, corrupt);
}

/** STEERING_CMD as decoded by the generated codec. */
typedef struct {
    double angle_rad;
    unsigned active, counter;
    bool crc_ok;
} test_steering_t;

static inline test_steering_t test_unpack_steering(const uint8_t data[8])
{
    struct latctl_steering_cmd_t m;
    (void)latctl_steering_cmd_unpack(&m, data, 8);
    return (test_steering_t){latctl_steering_cmd_steer_angle_decode(m.steer_angle), m.active,
                             m.counter, can_checksum_matches(LATCTL_STEERING_CMD_FRAME_ID, data)};
}

typedef struct {
    unsigned state, faults, counter;
    double lat_error_m, heading_error_rad;
    bool crc_ok;
} test_status_t;

static inline test_status_t test_unpack_status(const uint8_t data[8])
{
    struct latctl_latctl_status_t m;
    (void)latctl_latctl_status_unpack(&m, data, 8);
    return (test_status_t){m.state, m.faults, m.counter,
                           latctl_latctl_status_lat_error_decode(m.lat_error),
                           latctl_latctl_status_heading_error_decode(m.heading_error),
                           can_checksum_matches(LATCTL_LATCTL_STATUS_FRAME_ID, data)};
}

typedef struct {
    unsigned reason, clamp, clamp_count, counter;
    double blend, residual_rad;
    bool crc_ok;
} test_engage_status_t;

static inline test_engage_status_t test_unpack_engage_status(const uint8_t data[8])
{
    struct latctl_latctl_engage_status_t m;
    (void)latctl_latctl_engage_status_unpack(&m, data, 8);
    return (test_engage_status_t){
        m.inactive_reason, m.envelope_clamp, m.envelope_clamp_count, m.counter,
        latctl_latctl_engage_status_engage_blend_decode(m.engage_blend),
        latctl_latctl_engage_status_actuator_residual_decode(m.actuator_residual),
        can_checksum_matches(LATCTL_LATCTL_ENGAGE_STATUS_FRAME_ID, data)};
}

#endif /* APP_TEST_FRAMES_H */
