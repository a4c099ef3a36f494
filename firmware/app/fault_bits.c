/* fault_bits.c — names of the LATCTL_STATUS.FAULTS bits, for logs. */
#include "fault_bits.h"

const char *app_fault_bit_name(unsigned bit)
{
    static const char *const fault_names[FAULT_N_BITS] = {
        "TABLE_INVALID", "SPEED_TIMEOUT", "YAW_RATE_TIMEOUT", "POSE_TIMEOUT", "CHECKSUM_ERROR",
        "COUNTER_ERROR", "RANGE_ERROR",   "TRAJ_INVALID",     "TRAJ_STALE",   "NO_TRAJ",
        "BUS_ERROR",     "CYCLE_OVERRUN", "BAD_STATE",        "TX_ERROR",     "EPS_FAULT",
        "INTEGRATION_TIMEOUT",
    };
    return bit < FAULT_N_BITS ? fault_names[bit] : "?";
}

/* Append s at buf[used] as far as it fits in len (always NUL-terminated); the new length. */
static size_t append(char *buf, size_t len, size_t used, const char *s)
{
    size_t n = used;
    for (const char *p = s; *p != '\0' && n + 1u < len; p++) {
        buf[n] = *p;
        n++;
    }
    buf[n] = '\0';
    return n;
}

char *app_fault_bits_format(uint16_t mask, char *buf, size_t len)
{
    if (len == 0u) {
        return buf;
    }
    size_t used = append(buf, len, 0u, mask == 0u ? "none" : "");
    for (unsigned bit = 0u; bit < FAULT_N_BITS; bit++) {
        if ((mask & ((uint32_t)1u << bit)) != 0u) {
            if (used != 0u) {
                used = append(buf, len, used, "|");
            }
            used = append(buf, len, used, app_fault_bit_name(bit));
        }
    }
    return buf;
}
