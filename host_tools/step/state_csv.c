/* state_csv.c — see state_csv.h. */
#include "state_csv.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

enum { N_COLUMNS = 6 };

static size_t content_length(const char *line)
{
    size_t n = strlen(line);
    while (n > 0u && (line[n - 1u] == '\n' || line[n - 1u] == '\r')) {
        n--;
    }
    return n;
}

bool state_csv_is_header(const char *line)
{
    const size_t n = content_length(line);
    return n == strlen(STATE_CSV_HEADER) && memcmp(line, STATE_CSV_HEADER, n) == 0;
}

/* metres → int32 mm, half to even; false beyond the int32 range */
static bool to_mm(double m, int32_t *mm)
{
    const double r = nearbyint(m * 1000.0);
    if (!isfinite(r) || r > (double)INT32_MAX || r < (double)INT32_MIN) {
        return false;
    }
    *mm = (int32_t)r;
    return true;
}

bool state_csv_parse(const char *line, lat_state_t *out, char *why, size_t why_len)
{
    double v[N_COLUMNS];
    const char *p = line;
    const char *const end = line + content_length(line);
    for (int i = 0; i < N_COLUMNS; i++) {
        char *stop;
        errno = 0;
        v[i] = strtod(p, &stop);
        if (stop == p || errno == ERANGE) {
            snprintf(why, why_len, "column %d: expected a number", i + 1);
            return false;
        }
        p = stop;
        if (i + 1 < N_COLUMNS) {
            if (*p != ',') {
                snprintf(why, why_len, "expected %d comma-separated columns %s", N_COLUMNS,
                         STATE_CSV_HEADER);
                return false;
            }
            p++;
        }
    }
    if (p != end) {
        snprintf(why, why_len, "expected %d columns %s (text after the last one)", N_COLUMNS,
                 STATE_CSV_HEADER);
        return false;
    }
    if (!to_mm(v[0], &out->x_mm) || !to_mm(v[1], &out->y_mm)) {
        snprintf(why, why_len, "x, y must be finite and within +-2147 km");
        return false;
    }
    out->phi_rad = (float)v[2];
    out->vx_m_s = (float)v[3];
    out->vy_m_s = (float)v[4];
    out->yaw_rate_rad_s = (float)v[5];
    return true;
}
