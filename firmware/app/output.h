/*
 * output.h — the frames latctld sends each cycle: STEERING_CMD and LATCTL_STATUS.
 *
 * Both go out every cycle from the first, whatever the state, through the CAN layer's encoders
 * (COUNTER +1 mod 16 per frame built, CHECKSUM). What STEER_ANGLE holds:
 *   ACTIVE = 1: the controller's δ of this cycle (after the core's angle and rate limits);
 *   ACTIVE = 0: the last angle sent with ACTIVE = 1 (0 rad before the first engagement), so a
 *               receiver that wrongly applies it holds the wheel instead of snapping it; a
 *               receiver must not apply it.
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

typedef struct {
    uint8_t steering_counter;
    uint8_t status_counter;
    float last_active_angle_rad; /**< STEER_ANGLE while ACTIVE = 0 */
} output_t;

void output_init(output_t *o);

/**
 * Build this cycle's STEERING_CMD (ACTIVE = `active`, angle `delta_rad` when active) and
 * LATCTL_STATUS from `status`. Returns false when δ was refused and ACTIVE = 0 was sent instead.
 */
bool output_build(output_t *o, bool active, float delta_rad, const can_latctl_status_t *status,
                  struct can_frame *steering, struct can_frame *status_frame);

/** The STEERING_CMD sent at shutdown: ACTIVE = 0, the held angle. */
void output_build_final(output_t *o, struct can_frame *steering);

#endif /* OUTPUT_H */
