/* output.c — STEERING_CMD and LATCTL_STATUS frames (see output.h). */
#include "output.h"

#include <string.h>

#include "can_counter.h"

void output_init(output_t *o)
{
    memset(o, 0, sizeof *o);
}

static void frame_header(struct can_frame *f, uint32_t id)
{
    memset(f, 0, sizeof *f);
    f->can_id = id;
    f->len = CAN_FRAME_DLC;
}

/** The held, inactive command. Its angle encoded once already (or is 0), so it encodes. */
static void build_inactive(output_t *o, struct can_frame *steering)
{
    const can_steering_cmd_t cmd = {o->last_active_angle_rad, false};
    frame_header(steering, can_steering_cmd_frame_id);
    (void)can_frame_encode_steering_cmd(&cmd, o->steering_counter, steering->data);
    o->steering_counter = can_counter_next(o->steering_counter);
}

bool output_build(output_t *o, bool active, float delta_rad, const can_latctl_status_t *status,
                  struct can_frame *steering, struct can_frame *status_frame)
{
    bool ok = true;
    if (active) {
        const can_steering_cmd_t cmd = {delta_rad, true};
        frame_header(steering, can_steering_cmd_frame_id);
        if (can_frame_encode_steering_cmd(&cmd, o->steering_counter, steering->data) ==
            CAN_FRAME_OK) {
            o->last_active_angle_rad = delta_rad;
            o->steering_counter = can_counter_next(o->steering_counter);
        } else {
            ok = false;
            build_inactive(o, steering);
        }
    } else {
        build_inactive(o, steering);
    }
    frame_header(status_frame, can_latctl_status_frame_id);
    /* state comes from faults_step, always inside the VAL_ table: the encoder cannot refuse */
    (void)can_frame_encode_latctl_status(status, o->status_counter, status_frame->data);
    o->status_counter = can_counter_next(o->status_counter);
    return ok;
}

void output_build_final(output_t *o, struct can_frame *steering)
{
    build_inactive(o, steering);
}
