/*
 * fault_bits.h — the LATCTL_STATUS.FAULTS bits: one bit per reason the controller is not steering.
 *
 * The bit numbers are the CAN contract (dbc/latctl.dbc VAL_ table of FAULTS); they never change.
 * The masks are written in hex (bit n is 1 << n), a constant of the enum's width.
 * A set bit in a cycle means STEERING_CMD.ACTIVE = 0 in that same cycle, except the advisory
 * bits in FAULT_ADVISORY_MASK (see faults.h).
 */
#ifndef APP_FAULT_BITS_H
#define APP_FAULT_BITS_H

#include <stddef.h>
#include <stdint.h>

enum {
    FAULT_TABLE_INVALID = 0x0001u,    /**< no valid gain table for this vehicle */
    FAULT_SPEED_TIMEOUT = 0x0002u,    /**< VEHICLE_SPEED missing > 3 cycle times */
    FAULT_YAW_RATE_TIMEOUT = 0x0004u, /**< YAW_RATE missing > 3 cycle times */
    FAULT_POSE_TIMEOUT = 0x0008u,     /**< no paired POSE_XY + POSE_HEADING > 3 cycle times */
    FAULT_CHECKSUM_ERROR = 0x0010u,   /**< an input frame failed its CRC-8 this cycle */
    FAULT_COUNTER_ERROR = 0x0020u,    /**< an input stream's COUNTER policy tripped */
    FAULT_RANGE_ERROR = 0x0040u,      /**< an input signal outside its physical range, or bad DLC */
    FAULT_TRAJ_INVALID = 0x0080u,     /**< the newest published trajectory was rejected */
    FAULT_TRAJ_STALE = 0x0100u,       /**< the trajectory in use is older than the stale age */
    FAULT_NO_TRAJ = 0x0200u,          /**< no shm object, or never a valid trajectory */
    FAULT_BUS_ERROR = 0x0400u,        /**< controller error-passive or bus-off */
    FAULT_CYCLE_OVERRUN = 0x0800u,    /**< a cycle tick was missed */
    FAULT_BAD_STATE = 0x1000u,        /**< the core refused the sample (reverse / non-finite) */
    FAULT_TX_ERROR = 0x2000u,         /**< a frame could not be sent last cycle */
    FAULT_EPS_FAULT = 0x4000u,        /**< EPS_STATE TEMP/PERM_FAULT, or the actuator monitor's
                                           mismatch (LATCTL_ENGAGE_STATUS says which) */
    FAULT_INTEGRATION_TIMEOUT = 0x8000u, /**< STEERING_STATUS or ADAS_REQUEST missing > 3 cycle
                                               times */
};

#define FAULT_N_BITS 16u

/** The DBC VAL_ name of bit `bit` (0..15), or "?" for an unused bit. */
const char *app_fault_bit_name(unsigned bit);

/**
 * Write the names of the set bits of `mask`, '|'-separated ("none" when 0), into buf (always
 * NUL-terminated, truncated to len). Returns buf. O(FAULT_N_BITS).
 */
char *app_fault_bits_format(uint16_t mask, char *buf, size_t len);

#endif /* APP_FAULT_BITS_H */
