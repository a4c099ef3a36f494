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
 *               steps when the EPS takes over or hands back), or — when it gives none (NaN) —
 *               the angle of the previous frame (0 rad before the first). Not to be applied.
 * If the encoder refuses δ (non-finite or outside the DBC range: never with a vehicle file
 * whose max_steer fits the DBC, which start-up checks), the command goes out with ACTIVE = 0
 * and output_build reports it so the next cycle carries BAD_STATE.
 * Pure: fills struct can_frame values; the loop sends them. O(1).
 */
#ifndef OUTPUT_H
#define OUTPUT_H

#include <linux/can.h>
#include <stdbool.h>
#include <stdint.h>

#include "can_frames.h"
#include "safety_envelope.h"

typedef struct {
    uint8_t steering_counter;
    uint8_t status_counter;
    uint8_t engage_status_counter;
    int32_t last_raw;           /**< STEER_ANGLE (raw steps) of the last STEERING_CMD built */
    uint32_t clamp_count;       /**< ACTIVE frames the envelope clamped since init */
} output_t;

/** This cycle's command as the cycle decided it. */
typedef struct {
    bool active;
    float delta_rad;      /**< the controller's δ (used when active) */
    float hold_rad;       /**< STEER_ANGLE while inactive; NaN: the previous frame's angle */
    float vx_m_s;         /**< the latest measured speed, for the envelope */
} output_cmd_t;

/** What output_build did with the command. */
typedef struct {
    bool refused;         /**< δ could not be encoded: ACTIVE = 0 sent instead */
    bool clamped;         /**< the envelope changed the active angle */
    float sent_rad;       /**< STEER_ANGLE as encoded */
} output_sent_t;

void output_init(output_t *o);

/**
 * Build this cycle's STEERING_CMD from `cmd` (the envelope `limits` applied when active),
 * LATCTL_STATUS from `status` and LATCTL_ENGAGE_STATUS from `engage` (its envelope fields are
 * filled here). Returns what was sent.
 */
output_sent_t output_build(output_t *o, const safety_limits_t *limits, const output_cmd_t *cmd,
                           const can_latctl_status_t *status, can_latctl_engage_status_t *engage,
                           struct can_frame *steering, struct can_frame *status_frame,
                           struct can_frame *engage_frame);

/** The STEERING_CMD sent at shutdown: ACTIVE = 0, the angle of the last frame. */
void output_build_final(output_t *o, struct can_frame *steering);

/** STEER_ANGLE of the last STEERING_CMD built, rad. */
float output_last_angle_rad(const output_t *o);

#endif /* OUTPUT_H */
