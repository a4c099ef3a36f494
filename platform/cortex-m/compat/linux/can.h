/*
 * linux/can.h for the Cortex-M build only — the one type the app's headers take from Linux
 * (struct can_frame: CAN ID, payload length, 8 data bytes), with the fields the app uses laid
 * out as Linux does. A stop-gap until the app has its own frame struct at its border; the
 * host builds use the real header.
 */
#ifndef LATCTL_MCU_COMPAT_LINUX_CAN_H
#define LATCTL_MCU_COMPAT_LINUX_CAN_H

#include <stdint.h>

typedef uint32_t canid_t;

#define CAN_MAX_DLEN 8

struct can_frame {
    canid_t can_id;  /**< 11/29-bit identifier (the app uses standard IDs only) */
    uint8_t len;     /**< payload length, 0..8 */
    uint8_t pad_;
    uint8_t res0_;
    uint8_t len8_dlc_;
    uint8_t data[CAN_MAX_DLEN];
};

#endif /* LATCTL_MCU_COMPAT_LINUX_CAN_H */
