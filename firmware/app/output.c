/* output.c — STEERING_CMD (through the safety envelope), LATCTL_STATUS, LATCTL_ENGAGE_STATUS. */
#include "output.h"

#include <string.h>

#include "can_counter.h"

void app_output_init(app_output_t *o)
{
    (void)memset(o, 0, sizeof *o);
}

static void frame_header(app_frame_t *f, uint32_t id)
{
    (void)memset(f, 0, sizeof *f);
    f->id = id;
    f->len = CAN_FRAME_DLC;
}

/** One STEERING_CMD with a raw angle already known to be in range. */
static void build_steering(app_output_t *o, int32_t raw, bool active, app_frame_t *steering)
{
    frame_header(steering, can_steering_cmd_frame_id);
    /* raw is the last frame's or came from can_steer_angle_to_raw / the envelope (which only
     * moves it towards the last frame or zero): always inside the DBC range */
    (void)can_frame_encode_steering_cmd_raw(raw, active, o->steering_counter, steering->data);
    o->steering_counter = can_counter_next(o->steering_counter);
    o->last_raw = raw;
}

app_output_sent_t app_output_build(app_output_t *o, const safety_limits_t *limits,
                                   const app_output_cmd_t *cmd, const can_latctl_status_t *status,
                                   can_latctl_engage_status_t *engage, app_frame_t *steering,
                                   app_frame_t *status_frame, app_frame_t *engage_frame)
{
    app_output_sent_t sent = {false, false, 0.0f};
    int32_t raw = o->last_raw;
    bool active = cmd->active;
    if (active) {
        int32_t asked = 0;
        if (can_steer_angle_to_raw(cmd->delta_rad, &asked) == CAN_FRAME_OK) {
            raw = safety_envelope_check_raw(limits, cmd->vx_m_s, cmd->yaw_rate_rad_s, asked,
                                            o->last_raw, &sent.clamped);
            if (sent.clamped) {
                o->clamp_count = o->clamp_count == UINT32_MAX ? UINT32_MAX : o->clamp_count + 1u;
            }
        } else {
            sent.refused = true;
            active = false;
        }
    } else {
        int32_t hold = 0;
        /* a hold angle the DBC cannot carry (NaN: none given) keeps the previous frame's */
        if (can_steer_angle_to_raw(cmd->hold_rad, &hold) == CAN_FRAME_OK) {
            raw = hold;
        }
    }
    build_steering(o, raw, active, steering);
    sent.sent_rad = (float)can_steer_angle_from_raw(raw);

    frame_header(status_frame, can_latctl_status_frame_id);
    /* state comes from app_faults_step, always inside the VAL_ table: the encoder cannot refuse */
    (void)can_frame_encode_latctl_status(status, o->status_counter, status_frame->data);
    o->status_counter = can_counter_next(o->status_counter);

    engage->envelope_clamp = sent.clamped;
    engage->envelope_clamp_count = o->clamp_count;
    frame_header(engage_frame, can_latctl_engage_status_frame_id);
    /* the reason comes from app_engage_reason, always inside the VAL_ table */
    (void)can_frame_encode_latctl_engage_status(engage, o->engage_status_counter,
                                                engage_frame->data);
    o->engage_status_counter = can_counter_next(o->engage_status_counter);
    return sent;
}

void app_output_build_final(app_output_t *o, app_frame_t *steering)
{
    build_steering(o, o->last_raw, false, steering);
}

float app_output_last_angle_rad(const app_output_t *o)
{
    return (float)can_steer_angle_from_raw(o->last_raw);
}
