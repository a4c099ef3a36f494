/*
 * app_frame.h — a classic CAN data frame as the app takes and gives it: identifier, payload
 * length and eight data bytes. The platform converts: latctld to and from SocketCAN's struct
 * can_frame (platform/linux/daemon/loop.c), an MCU to and from its CAN controller's mailboxes
 * (platform/cortex-m: the replay's frame stream). Plain data, no padding beyond the struct's
 * natural alignment.
 */
#ifndef APP_FRAME_H
#define APP_FRAME_H

#include <stdint.h>

/** Longest classic CAN payload, bytes. */
#define APP_FRAME_MAX_LEN 8u

typedef struct {
    uint32_t id;                      /**< 11-bit standard identifier (the DBC's) */
    uint8_t len;                      /**< payload bytes, 0..APP_FRAME_MAX_LEN */
    uint8_t data[APP_FRAME_MAX_LEN];
} app_frame_t;

#endif /* APP_FRAME_H */
