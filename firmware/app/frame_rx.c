/* frame_rx.c — decode, check and assemble the input frames (see frame_rx.h). */
#include "frame_rx.h"

#include <stdio.h>
#include <string.h>

#include "fault_bits.h"

void app_frame_rx_init(app_frame_rx_t *rx)
{
    (void)memset(rx, 0, sizeof *rx); /* a zeroed can_counter_rx_t is a reset one */
}

static void reject(app_frame_rx_t *rx, uint16_t fault, const char *msg, const char *what,
                   const char *detail)
{
    rx->event_faults |= fault;
    rx->frames_rejected++;
    /* a message for the log: truncation to the buffer is acceptable */
    (void)snprintf(rx->last_problem, sizeof rx->last_problem, "%s: %s%s%s", msg, what,
                   detail[0] != '\0' ? " " : "", detail);
}

static void use_frame(app_inputs_t *in, const can_input_frame_t *f, int64_t t_ns)
{
    switch (f->kind) {
    case CAN_INPUT_VEHICLE_SPEED:
        app_inputs_on_speed(in, f->u.vehicle_speed.vx_m_s, f->u.vehicle_speed.vy_m_s, t_ns);
        break;
    case CAN_INPUT_YAW_RATE:
        app_inputs_on_yaw_rate(in, f->u.yaw_rate.yaw_rate_rad_s, t_ns);
        break;
    case CAN_INPUT_POSE_XY:
        app_inputs_on_pose_xy(in, f->u.pose_xy.x_mm, f->u.pose_xy.y_mm, f->counter);
        break;
    case CAN_INPUT_POSE_HEADING:
        /* an unpaired half is no error of the frame: inputs counts it (unpaired_halves) */
        (void)app_inputs_on_pose_heading(in, f->u.pose_heading.heading_rad, f->counter, t_ns);
        break;
    case CAN_INPUT_STEERING_STATUS:
        app_inputs_on_steering_status(in, &f->u.steering_status, t_ns);
        break;
    case CAN_INPUT_ADAS_REQUEST:
        app_inputs_on_adas_request(in, f->u.adas_request.engage, t_ns);
        break;
    case CAN_INPUT_KINDS: /* GCOVR_EXCL_LINE: not a kind; a decoded frame has one of the six */
    default:              /* GCOVR_EXCL_LINE: as above (can_frame_decode_input returned OK) */
        break;            /* GCOVR_EXCL_LINE: as above */
    }
}

bool app_frame_rx_handle(app_frame_rx_t *rx, app_inputs_t *in, uint32_t can_id, const uint8_t *data,
                         size_t len, int64_t t_ns)
{
    can_input_frame_t f;
    const can_frame_status_t st = can_frame_decode_input(can_id, data, len, &f);
    const bool closes = can_id == can_input_frame_id(CAN_INPUT_POSE_HEADING);
    switch (st) {
    case CAN_FRAME_OK:
        break;
    case CAN_FRAME_BAD_CHECKSUM:
        reject(rx, FAULT_CHECKSUM_ERROR, can_input_name(f.kind), "bad CHECKSUM", "");
        return closes;
    case CAN_FRAME_BAD_DLC:
        reject(rx, FAULT_RANGE_ERROR, can_input_name(f.kind), "bad DLC", "");
        return closes;
    case CAN_FRAME_OUT_OF_RANGE:
        /* the decoder names the signal of every OUT_OF_RANGE (can_frames.h) */
        reject(rx, FAULT_RANGE_ERROR, can_input_name(f.kind), "out of range:", f.bad_signal);
        return closes;
    case CAN_FRAME_UNKNOWN_ID:
    default:
        return false; /* the kernel filter passes input IDs only; nothing to judge */
    }
    const can_counter_result_t cr = can_counter_rx_check(&rx->counter[f.kind], f.counter);
    if (!can_counter_result_usable(cr)) {
        rx->frames_rejected++;
        (void)snprintf(rx->last_problem, sizeof rx->last_problem, "%s: COUNTER %s",
                       can_input_name(f.kind), can_counter_result_name(cr));
        return closes;
    }
    rx->frames_ok++;
    use_frame(in, &f, t_ns);
    return closes;
}

uint16_t app_frame_rx_take_faults(app_frame_rx_t *rx, uint16_t timeouts)
{
    /* the timeout bit of the stream a message belongs to (both pose halves are the pose) */
    static const uint16_t stream_timeout_bit[CAN_INPUT_KINDS] = {
        [CAN_INPUT_VEHICLE_SPEED] = FAULT_SPEED_TIMEOUT,
        [CAN_INPUT_YAW_RATE] = FAULT_YAW_RATE_TIMEOUT,
        [CAN_INPUT_POSE_XY] = FAULT_POSE_TIMEOUT,
        [CAN_INPUT_POSE_HEADING] = FAULT_POSE_TIMEOUT,
        [CAN_INPUT_STEERING_STATUS] = FAULT_INTEGRATION_TIMEOUT,
        [CAN_INPUT_ADAS_REQUEST] = FAULT_INTEGRATION_TIMEOUT,
    };
    uint16_t faults = rx->event_faults;
    rx->event_faults = 0;
    for (unsigned k = 0u; k < (unsigned)CAN_INPUT_KINDS; k++) {
        can_counter_rx_t *c = &rx->counter[k];
        if ((timeouts & stream_timeout_bit[k]) != 0u) {
            can_counter_rx_resync(c);
        }
        if (can_counter_rx_faulted(c)) {
            faults |= FAULT_COUNTER_ERROR;
        }
    }
    return faults;
}
