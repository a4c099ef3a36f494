/*
 * codec_cli.c — a line-oriented driver of the C CAN layer, so the Python tests can check it
 * against cantools (tests/python/test_dbc_codec.py, test_crc.py). Not a product tool.
 *
 * One command per stdin line, one answer line on stdout (payloads as 16 hex digits):
 *   decode ID HEX          -> status=S kind=NAME counter=C [SIGNAL=value ...] [bad=SIGNAL]
 *                             (X and Y printed as integer millimetres: X_MM=, Y_MM=)
 *   steer ANGLE ACTIVE CTR -> status=S [hex=HEX]
 *   status STATE FAULTS LAT_ERROR HEADING_ERROR CTR -> status=S [hex=HEX]
 *   engage REASON CLAMP COUNT BLEND RESIDUAL CTR    -> status=S [hex=HEX] (LATCTL_ENGAGE_STATUS)
 *   crc HEX                -> crc=XX (CRC-8/SAE-J1850 of any number of bytes, may be empty: "crc -")
 *   frame_crc ID HEX       -> crc=XX (the CHECKSUM the frame must carry)
 * A malformed line answers "error=..."; the exit status is 0 when stdin ends.
 */
#include <ctype.h>
#include <inttypes.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "can_frames.h"
#include "crc8_j1850.h"

#define MAX_BYTES 256u

/* Parse hex digits into bytes; "-" is the empty string. Returns the byte count or -1. */
static long parse_hex(const char *text, uint8_t *bytes, size_t cap)
{
    if (strcmp(text, "-") == 0) {
        return 0;
    }
    const size_t digits = strlen(text);
    if (digits % 2u != 0u || digits / 2u > cap) {
        return -1;
    }
    for (size_t i = 0; i < digits / 2u; ++i) {
        unsigned value = 0;
        if (!isxdigit((unsigned char)text[2u * i]) || !isxdigit((unsigned char)text[2u * i + 1u]) ||
            sscanf(text + 2u * i, "%2x", &value) != 1) {
            return -1;
        }
        bytes[i] = (uint8_t)value;
    }
    return (long)(digits / 2u);
}

static void print_hex(const uint8_t *bytes, size_t len)
{
    for (size_t i = 0; i < len; ++i) {
        printf("%02X", bytes[i]);
    }
}

static void do_decode(uint32_t id, const uint8_t *data, size_t len)
{
    can_input_frame_t f;
    const can_frame_status_t st = can_frame_decode_input(id, data, len, &f);
    printf("status=%s", can_frame_status_name(st));
    if (st == CAN_FRAME_OK || st == CAN_FRAME_OUT_OF_RANGE) {
        printf(" kind=%s counter=%u", can_input_name(f.kind), (unsigned)f.counter);
        switch (f.kind) {
        case CAN_INPUT_VEHICLE_SPEED:
            printf(" VX=%.9g VY=%.9g", (double)f.u.vehicle_speed.vx_m_s,
                   (double)f.u.vehicle_speed.vy_m_s);
            break;
        case CAN_INPUT_YAW_RATE:
            printf(" YAW_RATE=%.9g", (double)f.u.yaw_rate.yaw_rate_rad_s);
            break;
        case CAN_INPUT_POSE_XY:
            printf(" X_MM=%" PRId32 " Y_MM=%" PRId32, f.u.pose_xy.x_mm, f.u.pose_xy.y_mm);
            break;
        case CAN_INPUT_POSE_HEADING:
            printf(" HEADING=%.9g", (double)f.u.pose_heading.heading_rad);
            break;
        case CAN_INPUT_STEERING_STATUS:
            printf(" ROAD_WHEEL_ANGLE=%.9g DRIVER_TORQUE=%.9g EPS_STATE=%u",
                   (double)f.u.steering_status.road_wheel_angle_rad,
                   (double)f.u.steering_status.driver_torque_nm,
                   (unsigned)f.u.steering_status.eps_state);
            break;
        case CAN_INPUT_ADAS_REQUEST:
            printf(" ENGAGE=%u", f.u.adas_request.engage ? 1u : 0u);
            break;
        case CAN_INPUT_KINDS:
            break;
        }
        if (f.bad_signal != NULL) {
            printf(" bad=%s", f.bad_signal);
        }
    }
    printf("\n");
}

static void print_encoded(can_frame_status_t st, const uint8_t frame[CAN_FRAME_DLC])
{
    printf("status=%s", can_frame_status_name(st));
    if (st == CAN_FRAME_OK) {
        printf(" hex=");
        print_hex(frame, CAN_FRAME_DLC);
    }
    printf("\n");
}

static void do_line(char *line)
{
    char cmd[16] = {0}, a[600] = {0}, b[600] = {0}, c[64] = {0}, d[64] = {0}, e[64] = {0},
         g[64] = {0};
    const int n = sscanf(line, "%15s %599s %599s %63s %63s %63s %63s", cmd, a, b, c, d, e, g);
    uint8_t bytes[MAX_BYTES];
    uint8_t frame[CAN_FRAME_DLC] = {0};
    if (n >= 3 && strcmp(cmd, "decode") == 0) {
        const long len = parse_hex(b, bytes, MAX_BYTES);
        if (len < 0) {
            printf("error=bad-hex\n");
            return;
        }
        do_decode((uint32_t)strtoul(a, NULL, 0), bytes, (size_t)len);
    } else if (n >= 4 && strcmp(cmd, "steer") == 0) {
        const can_steering_cmd_t cmdv = {.steer_angle_rad = strtof(a, NULL),
                                         .active = strtol(b, NULL, 0) != 0};
        print_encoded(can_frame_encode_steering_cmd(&cmdv, (uint8_t)strtoul(c, NULL, 0), frame),
                      frame);
    } else if (n >= 6 && strcmp(cmd, "status") == 0) {
        const can_latctl_status_t st = {.state = (can_latctl_state_t)strtol(a, NULL, 0),
                                        .faults = (uint16_t)strtoul(b, NULL, 0),
                                        .lat_error_m = strtof(c, NULL),
                                        .heading_error_rad = strtof(d, NULL)};
        print_encoded(can_frame_encode_latctl_status(&st, (uint8_t)strtoul(e, NULL, 0), frame),
                      frame);
    } else if (n >= 7 && strcmp(cmd, "engage") == 0) {
        const can_latctl_engage_status_t st = {
            .reason = (can_inactive_reason_t)strtol(a, NULL, 0),
            .envelope_clamp = strtol(b, NULL, 0) != 0,
            .envelope_clamp_count = (uint32_t)strtoul(c, NULL, 0),
            .engage_blend = strtof(d, NULL),
            .actuator_residual_rad = strtof(e, NULL)};
        print_encoded(
            can_frame_encode_latctl_engage_status(&st, (uint8_t)strtoul(g, NULL, 0), frame),
            frame);
    } else if (n >= 2 && strcmp(cmd, "crc") == 0) {
        const long len = parse_hex(a, bytes, MAX_BYTES);
        if (len < 0) {
            printf("error=bad-hex\n");
            return;
        }
        printf("crc=%02X\n", crc8_j1850(bytes, (size_t)len));
    } else if (n >= 3 && strcmp(cmd, "frame_crc") == 0) {
        if (parse_hex(b, bytes, MAX_BYTES) != (long)CAN_FRAME_DLC) {
            printf("error=bad-hex\n");
            return;
        }
        printf("crc=%02X\n", can_checksum_compute((uint32_t)strtoul(a, NULL, 0), bytes));
    } else {
        printf("error=bad-command\n");
    }
}

int main(void)
{
    char line[1024];
    while (fgets(line, sizeof line, stdin) != NULL) {
        do_line(line);
        if (fflush(stdout) != 0) {
            return 1;
        }
    }
    return 0;
}
