/* vehicle_file_load.c — read a vehicle file, then parse it (see vehicle_file_load.h). */
#include "vehicle_file_load.h"

#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

bool vehicle_file_load(const char *path, vehicle_file_t *out, char *err, size_t err_len)
{
    memset(out, 0, sizeof *out);
    FILE *f = fopen(path, "rb");
    if (f == NULL) {
        if (err_len > 0u) {
            (void)snprintf(err, err_len, "%s: cannot open: %s", path, strerror(errno));
        }
        return false;
    }
    /* one byte more than allowed, so an oversized file is told apart from a full one */
    char *buf = malloc(VEHICLE_FILE_MAX_BYTES + 1u);
    if (buf == NULL) {
        (void)fclose(f);
        if (err_len > 0u) {
            (void)snprintf(err, err_len, "%s: out of memory", path);
        }
        return false;
    }
    const size_t n = fread(buf, 1, VEHICLE_FILE_MAX_BYTES + 1u, f);
    const bool read_error = ferror(f) != 0;
    const int saved_errno = errno;
    (void)fclose(f);
    bool ok = false;
    if (read_error) {
        if (err_len > 0u) {
            (void)snprintf(err, err_len, "%s: cannot read: %s", path, strerror(saved_errno));
        }
    } else if (n > VEHICLE_FILE_MAX_BYTES) {
        if (err_len > 0u) {
            (void)snprintf(err, err_len, "%s: larger than %u bytes", path, VEHICLE_FILE_MAX_BYTES);
        }
    } else {
        ok = vehicle_file_parse(buf, n, path, out, err, err_len);
    }
    free(buf);
    return ok;
}
