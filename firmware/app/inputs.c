/* inputs.c — sample assembly and per-stream ages (see inputs.h). */
#include "inputs.h"

#include <string.h>

#include "fault_bits.h"

void app_inputs_init(app_inputs_t *in, int64_t timeout_ns)
{
    (void)memset(in, 0, sizeof *in);
    in->timeout_ns = timeout_ns;
}

static void stream_updated(app_inputs_t *in, app_input_stream_t s, int64_t t_ns)
{
    in->seen[s] = true;
    in->last_ns[s] = t_ns;
    in->updates[s]++;
}

void app_inputs_on_speed(app_inputs_t *in, float vx_m_s, float vy_m_s, int64_t t_ns)
{
    in->state.vx_m_s = vx_m_s;
    in->state.vy_m_s = vy_m_s;
    stream_updated(in, INPUT_STREAM_SPEED, t_ns);
}

void app_inputs_on_yaw_rate(app_inputs_t *in, float yaw_rate_rad_s, int64_t t_ns)
{
    in->state.yaw_rate_rad_s = yaw_rate_rad_s;
    stream_updated(in, INPUT_STREAM_YAW_RATE, t_ns);
}

void app_inputs_on_pose_xy(app_inputs_t *in, int32_t x_mm, int32_t y_mm, uint8_t counter)
{
    if (in->xy_pending) {
        in->unpaired_halves++; /* the previous XY never met its heading */
    }
    in->xy_pending = true;
    in->xy_counter = counter;
    in->xy_x_mm = x_mm;
    in->xy_y_mm = y_mm;
}

bool app_inputs_on_pose_heading(app_inputs_t *in, float heading_rad, uint8_t counter, int64_t t_ns)
{
    const bool paired = in->xy_pending && in->xy_counter == counter;
    if (!paired) {
        in->unpaired_halves += in->xy_pending ? 2u : 1u;
        in->xy_pending = false;
        return false;
    }
    in->xy_pending = false;
    in->state.x_mm = in->xy_x_mm;
    in->state.y_mm = in->xy_y_mm;
    in->state.phi_rad = heading_rad;
    stream_updated(in, INPUT_STREAM_POSE, t_ns);
    return true;
}

void app_inputs_on_steering_status(app_inputs_t *in, const can_steering_status_t *st, int64_t t_ns)
{
    in->steering = *st;
    stream_updated(in, INPUT_STREAM_STEERING, t_ns);
}

void app_inputs_on_adas_request(app_inputs_t *in, bool engage, int64_t t_ns)
{
    in->engage = engage;
    stream_updated(in, INPUT_STREAM_ADAS, t_ns);
}

uint16_t app_inputs_timeout_faults(const app_inputs_t *in, int64_t now_ns)
{
    static const uint16_t bit[INPUT_N_STREAMS] = {
        [INPUT_STREAM_SPEED] = FAULT_SPEED_TIMEOUT,
        [INPUT_STREAM_YAW_RATE] = FAULT_YAW_RATE_TIMEOUT,
        [INPUT_STREAM_POSE] = FAULT_POSE_TIMEOUT,
        [INPUT_STREAM_STEERING] = FAULT_INTEGRATION_TIMEOUT,
        [INPUT_STREAM_ADAS] = FAULT_INTEGRATION_TIMEOUT,
    };
    uint16_t faults = 0;
    for (unsigned s = 0u; s < (unsigned)INPUT_N_STREAMS; s++) {
        if (!in->seen[s] || now_ns - in->last_ns[s] > in->timeout_ns) {
            faults |= bit[s];
        }
    }
    return faults;
}

const lat_state_t *app_inputs_sample(const app_inputs_t *in)
{
    return &in->state;
}
