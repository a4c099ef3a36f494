/*
 * candump_log.h — one line of a candump -l / python-can `.log` CAN log.
 *
 * Line format: `(SECONDS.MICROS) IFACE ID#HEXDATA`, e.g. `(1700000000.123456) vcan0 200#0A0B...`,
 * as written by `candump -l` and python-can's CanutilsLogWriter (which appends a direction
 * flag, ` T` or ` R`), and as cantools' log reader and `canplayer` accept.
 * Classic CAN data frames with 11- or 29-bit IDs; remote (`R`) and CAN FD (`##`) lines are
 * reported as unsupported.
 */
#ifndef CANDUMP_LOG_H
#define CANDUMP_LOG_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

typedef struct {
    double time_s;
    uint32_t id;
    uint8_t len;
    uint8_t data[8];
} candump_frame_t;

typedef enum {
    CANDUMP_OK = 0,
    CANDUMP_BLANK,       /**< empty or comment line: skip */
    CANDUMP_MALFORMED,   /**< not `(time) iface id#data` */
    CANDUMP_UNSUPPORTED, /**< remote or CAN FD frame */
} candump_status_t;

/** Parse one NUL-terminated line. O(line length). */
candump_status_t candump_parse_line(const char *line, candump_frame_t *out);

#endif /* CANDUMP_LOG_H */
