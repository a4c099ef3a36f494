/*
 * frame_port.h — where the MCU replay's bytes come from and go to: a byte source for the frame
 * stream (mcu_stream.h) and a byte sink for the answered frames. On the Cortex-M images they
 * are semihosting files (semihost_file.h); the host build of the same loop uses stdio.
 */
#ifndef FRAME_PORT_H
#define FRAME_PORT_H

#include <stdbool.h>
#include <stdint.h>

typedef struct {
    void *ctx;
    /** Read exactly `len` bytes into `buf`; false at the end of the stream or on an error. */
    bool (*read)(void *ctx, void *buf, uint32_t len);
    /** Write `len` bytes; false on an error. */
    bool (*write)(void *ctx, const void *buf, uint32_t len);
} frame_port_t;

#endif /* FRAME_PORT_H */
