/*
 * output.h — the frames latctld sends each cycle: STEERING_CMD, LATCTL_STATUS and
 * LATCTL_ENGAGE_STATUS, with the safety envelope at the transmit point.
 *
 * All three go out every cycle from the first, whatever the state, through the CAN layer's
 * encoders (COUNTER +1 mod 16 per frame built, CHECKSUM). What STEER_ANGLE holds:
 *   ACTIVE = 1: the controller's δ of this cycle, rounded to the DBC step, then passed through
 *               safety_envelope_check_raw (firmware/safety) against the previous frame's raw
 *               angle and the latest speed: the frame carries exactly the value checked; a
 *               clamp sets ENVELOPE_CLAMP and counts in ENVELOPE_CLAMP_COUNT;
 *   ACTIVE = 0: the hold angle the caller gives (the measured road-wheel angle, so nothing
 *               steps when the EPS takes over or hands back), or — when it gives none (NaN) or
 *               one the DBC cannot carry — the angle of the previous frame (0 rad before the
 *               first). Not to be applied.
 * If the encoder refuses δ (non-finite or outside the DBC range: never with a vehicle file
 * whose max_steer fits the DBC, which start-up checks), the command goes out with ACTIVE = 0
 * and app_output_build reports it so the next cycle carries BAD_STATE.
 * Pure: fills app_frame_t values; the loop sends them. O(1).
 */
#ifndef APP_OUTPUT_H
#define APP_OUTPUT_H

#include <stdbool.h>
#include <stdint.h>

#include "app_frame.h"
#include "can_frames.h"
#include "safety_envelope.h"

typedef struct {
    uint8_t steering_counter;
    uint8_t status_counter;
    uint8_t engage_status_counter;
    int32_t last_raw;           /**< STEER_ANGLE (raw steps) of the last STEERING_CMD built */
    uint32_t clamp_count;       /**< ACTIVE frames the envelope clamped since init */
} app_output_t;

/** This cycle's command as the cycle decided it. */
typedef struct {
    bool active;
    float delta_rad;      /**< the controller's δ (used when active) */
    float hold_rad;       /**< STEER_ANGLE while inactive; NaN: the previous frame's angle */
    float vx_m_s;         /**< the latest measured speed, for the envelope */
    float yaw_rate_rad_s; /**< the latest measured yaw rate, for the envelope */
} app_output_cmd_t;

/** What app_output_build did with the command. */
typedef struct {
    bool refused;         /**< δ could not be encoded: ACTIVE = 0 sent instead */
    bool clamped;         /**< the envelope changed the active angle */
    float sent_rad;       /**< STEER_ANGLE as encoded */
} app_output_sent_t;

void app_output_init(app_output_t *o);

/**
 * Build this cycle's STEERING_CMD from `cmd` (the envelope `limits` applied when active),
 * LATCTL_STATUS from `status` and LATCTL_ENGAGE_STATUS from `engage` (its envelope fields are
 * filled here). Returns what was sent.
 */
app_output_sent_t app_output_build(app_output_t *o, const safety_limits_t *limits,
                                   const app_output_cmd_t *cmd, const can_latctl_status_t *status,
                                   can_latctl_engage_status_t *engage, app_frame_t *steering,
                                   app_frame_t *status_frame, app_frame_t *engage_frame);

/** The STEERING_CMD sent at shutdown: ACTIVE = 0, the angle of the last frame. */
void app_output_build_final(app_output_t *o, app_frame_t *steering);

/** STEER_ANGLE of the last STEERING_CMD built, rad. */
float app_output_last_angle_rad(const app_output_t *o);

#endif /* APP_OUTPUT_H */
