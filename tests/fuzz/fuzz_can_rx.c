/*
 * fuzz_can_rx — every input frame decoder, the counter/CRC layer and the sample assembly.
 *
 * The input is a stream of records [id_lo, id_hi&7, len, 8 data bytes]: frames as they could
 * arrive on a hostile bus. Each goes through app_frame_rx_handle, latctld's one entry for received
 * frames. Invariants: no crash or UB (ASan/UBSan), a frame the decoder accepts carries finite
 * values inside the DBC ranges, a rejected frame leaves the assembled sample unchanged, and the
 * sample is always finite.
 */
#include <math.h>
#include <stdint.h>
#include <string.h>

#include "can_frames.h"
#include "frame_rx.h"
#include "fuzz_check.h"
#include "inputs.h"

static void check_decoded(const can_input_frame_t *f)
{
    switch (f->kind) {
    case CAN_INPUT_VEHICLE_SPEED:
        FUZZ_CHECK(isfinite(f->u.vehicle_speed.vx_m_s) && isfinite(f->u.vehicle_speed.vy_m_s));
        FUZZ_CHECK(f->u.vehicle_speed.vx_m_s >= -10.0f && f->u.vehicle_speed.vx_m_s <= 70.0f);
        FUZZ_CHECK(fabsf(f->u.vehicle_speed.vy_m_s) <= 20.0f);
        break;
    case CAN_INPUT_YAW_RATE:
        FUZZ_CHECK(isfinite(f->u.yaw_rate.yaw_rate_rad_s));
        FUZZ_CHECK(fabsf(f->u.yaw_rate.yaw_rate_rad_s) <= 2.5f);
        break;
    case CAN_INPUT_POSE_XY:
        FUZZ_CHECK(f->u.pose_xy.x_mm >= -33554432 && f->u.pose_xy.x_mm <= 33554431);
        FUZZ_CHECK(f->u.pose_xy.y_mm >= -33554432 && f->u.pose_xy.y_mm <= 33554431);
        break;
    case CAN_INPUT_POSE_HEADING:
        FUZZ_CHECK(isfinite(f->u.pose_heading.heading_rad));
        FUZZ_CHECK(fabsf(f->u.pose_heading.heading_rad) <= 3.1417f);
        break;
    case CAN_INPUT_STEERING_STATUS:
        FUZZ_CHECK(isfinite(f->u.steering_status.road_wheel_angle_rad));
        FUZZ_CHECK(fabsf(f->u.steering_status.road_wheel_angle_rad) <= 0.8f);
        FUZZ_CHECK(isfinite(f->u.steering_status.driver_torque_nm));
        FUZZ_CHECK(fabsf(f->u.steering_status.driver_torque_nm) <= 50.0f);
        FUZZ_CHECK((unsigned)f->u.steering_status.eps_state <= (unsigned)CAN_EPS_PERM_FAULT);
        break;
    case CAN_INPUT_ADAS_REQUEST:
        break;
    case CAN_INPUT_KINDS:
        FUZZ_CHECK(0);
        break;
    }
    FUZZ_CHECK(f->counter <= 15u);
}

static bool sample_finite(const lat_state_t *s)
{
    return isfinite(s->phi_rad) && isfinite(s->vx_m_s) && isfinite(s->vy_m_s) &&
           isfinite(s->yaw_rate_rad_s);
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    static app_frame_rx_t rx;
    static app_inputs_t in;
    app_frame_rx_init(&rx);
    app_inputs_init(&in, 30000000);
    int64_t t_ns = 0;
    for (size_t off = 0; off + 11u <= size; off += 11u) {
        const uint32_t id = (uint32_t)data[off] | ((uint32_t)(data[off + 1] & 7u) << 8);
        const size_t len = data[off + 2] % 9u;
        const uint8_t *payload = &data[off + 3];

        can_input_frame_t dec;
        const can_frame_status_t st = can_frame_decode_input(id, payload, len, &dec);
        if (st == CAN_FRAME_OK) {
            check_decoded(&dec);
        }
        const lat_state_t before = in.state;
        (void)app_frame_rx_handle(&rx, &in, id, payload, len, t_ns);
        if (st != CAN_FRAME_OK) {
            FUZZ_CHECK(memcmp(&before, &in.state, sizeof before) == 0);
        }
        FUZZ_CHECK(sample_finite(&in.state));
        (void)app_frame_rx_take_faults(&rx, app_inputs_timeout_faults(&in, t_ns));
        t_ns += 2500000;
    }
    return 0;
}
