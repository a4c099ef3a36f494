/*
 * semihost_file.h — files on the host through ARM semihosting (SYS_OPEN, SYS_READ, SYS_WRITE,
 * SYS_CLOSE; "Semihosting for AArch32 and AArch64" v2.0), as frame ports (frame_port.h).
 * Paths are the host's, relative to the directory qemu runs in. For qemu or a debugger only:
 * without one attached the BKPT faults.
 */
#ifndef SEMIHOST_FILE_H
#define SEMIHOST_FILE_H

#include <stdbool.h>
#include <stdint.h>

#include "frame_port.h"

typedef struct {
    int32_t handle; /**< −1 when not open */
} semihost_file_t;

/** Open `path` for binary reading (`write` false) or writing (truncated). */
bool semihost_file_open(semihost_file_t *f, const char *path, bool write);

void semihost_file_close(semihost_file_t *f);

/** A port reading from / writing to an open file. */
frame_port_t semihost_file_port(semihost_file_t *f);

#endif /* SEMIHOST_FILE_H */
