/* fault_bits.c — names of the LATCTL_STATUS.FAULTS bits, for logs. */
#include "fault_bits.h"

#include <stdio.h>

static const char *const fault_names[FAULT_N_BITS] = {
    "TABLE_INVALID", "SPEED_TIMEOUT", "YAW_RATE_TIMEOUT", "POSE_TIMEOUT", "CHECKSUM_ERROR",
    "COUNTER_ERROR", "RANGE_ERROR",   "TRAJ_INVALID",     "TRAJ_STALE",   "NO_TRAJ",
    "BUS_ERROR",     "CYCLE_OVERRUN", "BAD_STATE",        "TX_ERROR",     "EPS_FAULT",
    "INTEGRATION_TIMEOUT",
};

const char *app_fault_bit_name(unsigned bit)
{
    return bit < FAULT_N_BITS ? fault_names[bit] : "?";
}

char *app_fault_bits_format(uint16_t mask, char *buf, size_t len)
{
    if (len == 0) {
        return buf;
    }
    buf[0] = '\0';
    if (mask == 0) {
        snprintf(buf, len, "none");
        return buf;
    }
    size_t used = 0;
    for (unsigned bit = 0; bit < 16u && used < len; bit++) {
        if ((mask & (1u << bit)) == 0) {
            continue;
        }
        int n = snprintf(buf + used, len - used, "%s%s", used ? "|" : "", app_fault_bit_name(bit));
        if (n < 0) {
            break;
        }
        used += (size_t)n;
    }
    return buf;
}
