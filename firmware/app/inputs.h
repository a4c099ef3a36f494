/*
 * inputs.h — sample assembly: the latest vehicle state from the input streams, and their ages.
 *
 * Three streams feed one lat_state_t: VEHICLE_SPEED (vx, vy), YAW_RATE, and the pose, which
 * comes in two halves: POSE_XY then POSE_HEADING with the same COUNTER. Only a matching pair
 * updates the pose (a half whose partner is missing or carries another counter is dropped, and
 * the pose stream then ages). Each stream remembers when it was last updated; a stream older
 * than timeout_ns (3 cycle times) at a cycle is a timeout fault. Values handed in here have
 * already passed the CAN layer's checksum, counter and range checks.
 *
 * Two more streams are latest-value inputs, not part of the sample: STEERING_STATUS (the EPS's
 * measured road-wheel angle, driver torque and state) and ADAS_REQUEST (the ENGAGE switch). In
 * frame-trigger mode those received before the closing POSE_HEADING count for its cycle. Either
 * older than timeout_ns is the INTEGRATION_TIMEOUT fault.
 *
 * Time is the daemon clock in ns (CLOCK_MONOTONIC in timer mode, closed samples × cycle time in
 * frame mode). Pure logic: no I/O. Every call O(1).
 */
#ifndef APP_INPUTS_H
#define APP_INPUTS_H

#include <stdbool.h>
#include <stdint.h>

#include "can_frames.h"
#include "lat_types.h"

typedef enum {
    INPUT_STREAM_SPEED = 0,
    INPUT_STREAM_YAW_RATE = 1,
    INPUT_STREAM_POSE = 2,
    INPUT_STREAM_STEERING = 3, /**< STEERING_STATUS */
    INPUT_STREAM_ADAS = 4,     /**< ADAS_REQUEST */
    INPUT_N_STREAMS = 5,
} app_input_stream_t;

typedef struct {
    int64_t timeout_ns;               /**< a stream older than this is a timeout */
    bool seen[INPUT_N_STREAMS];       /**< ever updated */
    int64_t last_ns[INPUT_N_STREAMS]; /**< time of the last update */
    uint32_t updates[INPUT_N_STREAMS]; /**< updates so far (wraps): tells a fresh value */
    lat_state_t state;                /**< latest values of every stream */
    can_steering_status_t steering;   /**< latest STEERING_STATUS */
    bool engage;                      /**< latest ADAS_REQUEST.ENGAGE (false before one) */
    bool xy_pending;                  /**< a POSE_XY half waits for its heading */
    uint8_t xy_counter;
    int32_t xy_x_mm, xy_y_mm;
    uint32_t unpaired_halves;         /**< pose halves dropped for want of a partner */
} app_inputs_t;

/** Forget everything; every stream unseen. timeout_ns > 0. */
void app_inputs_init(app_inputs_t *in, int64_t timeout_ns);

/** A valid VEHICLE_SPEED frame received at t_ns. */
void app_inputs_on_speed(app_inputs_t *in, float vx_m_s, float vy_m_s, int64_t t_ns);

/** A valid YAW_RATE frame received at t_ns. */
void app_inputs_on_yaw_rate(app_inputs_t *in, float yaw_rate_rad_s, int64_t t_ns);

/** A valid POSE_XY frame (map position in mm, its 4-bit COUNTER); waits for its heading. */
void app_inputs_on_pose_xy(app_inputs_t *in, int32_t x_mm, int32_t y_mm, uint8_t counter);

/**
 * A valid POSE_HEADING frame received at t_ns. When the pending POSE_XY carries the same counter
 * the pose is updated and true returned; otherwise the halves are dropped (counted in
 * unpaired_halves) and false returned.
 */
bool app_inputs_on_pose_heading(app_inputs_t *in, float heading_rad, uint8_t counter, int64_t t_ns);

/** A valid STEERING_STATUS frame received at t_ns. */
void app_inputs_on_steering_status(app_inputs_t *in, const can_steering_status_t *st, int64_t t_ns);

/** A valid ADAS_REQUEST frame received at t_ns. */
void app_inputs_on_adas_request(app_inputs_t *in, bool engage, int64_t t_ns);

/** FAULT_*_TIMEOUT bits of the streams older than timeout_ns (or never seen) at now_ns. */
uint16_t app_inputs_timeout_faults(const app_inputs_t *in, int64_t now_ns);

/** The latest sample; meaningful only for streams without a timeout. */
const lat_state_t *app_inputs_sample(const app_inputs_t *in);

#endif /* APP_INPUTS_H */
