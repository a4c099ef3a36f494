/* traj_csv.c — see traj_csv.h. */
#include "traj_csv.h"

#include <errno.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/** Parse exactly four comma-separated finite numbers. */
static bool parse_row(char *line, double v[4])
{
    char *p = line;
    for (int i = 0; i < 4; i++) {
        char *end;
        errno = 0;
        v[i] = strtod(p, &end);
        if (end == p || errno != 0 || !isfinite(v[i])) {
            return false;
        }
        p = end;
        if (i < 3) {
            if (*p != ',') {
                return false;
            }
            p++;
        }
    }
    while (*p == ' ' || *p == '\r' || *p == '\n') {
        p++;
    }
    return *p == '\0';
}

static bool grow(traj_csv_t *t, size_t *cap, size_t need)
{
    if (need <= *cap) {
        return true;
    }
    const size_t cap2 = *cap == 0 ? 1024u : *cap * 2u;
    lat_traj_point_t *p = realloc(t->points, cap2 * sizeof *p);
    if (p == NULL) {
        return false;
    }
    t->points = p;
    *cap = cap2;
    return true;
}

bool traj_csv_load(const char *path, uint32_t id, traj_csv_t *out, char *err, size_t err_len)
{
    memset(out, 0, sizeof *out);
    FILE *f = fopen(path, "r");
    if (f == NULL) {
        snprintf(err, err_len, "%s: %s", path, strerror(errno));
        return false;
    }
    char line[512];
    bool ok = fgets(line, sizeof line, f) != NULL && strncmp(line, "x,y,theta,kappa", 15) == 0;
    if (!ok) {
        snprintf(err, err_len, "%s:1: header must be x,y,theta,kappa", path);
    }
    size_t n = 0, cap = 0, lineno = 1;
    double x0 = 0.0, y0 = 0.0;
    while (ok && fgets(line, sizeof line, f) != NULL) {
        lineno++;
        double v[4];
        if (!parse_row(line, v)) {
            snprintf(err, err_len, "%s:%zu: expected four finite numbers x,y,theta,kappa", path,
                     lineno);
            ok = false;
            break;
        }
        if (n == 0) {
            /* nearbyint rounds half to even, as Python's round() does in latctl-traj. */
            x0 = nearbyint(v[0] * 1000.0) / 1000.0;
            y0 = nearbyint(v[1] * 1000.0) / 1000.0;
            if (fabs(x0) > 2.0e6 || fabs(y0) > 2.0e6) {
                snprintf(err, err_len, "%s:%zu: first point beyond the ±2000 km int32-mm frame",
                         path, lineno);
                ok = false;
                break;
            }
        }
        if (!grow(out, &cap, n + 1u)) {
            snprintf(err, err_len, "%s: out of memory", path);
            ok = false;
            break;
        }
        out->points[n++] = (lat_traj_point_t){.x_m = (float)(v[0] - x0),
                                              .y_m = (float)(v[1] - y0),
                                              .theta_rad = (float)v[2],
                                              .kappa_1_m = (float)v[3]};
    }
    fclose(f);
    if (ok && n < 2u) {
        snprintf(err, err_len, "%s: %zu point(s); a trajectory needs at least 2", path, n);
        ok = false;
    }
    if (!ok) {
        traj_csv_free(out);
        return false;
    }
    out->view = (lat_traj_t){.points = out->points,
                             .count = (uint32_t)n,
                             .origin_x_mm = (int32_t)lround(x0 * 1000.0),
                             .origin_y_mm = (int32_t)lround(y0 * 1000.0),
                             .id = id};
    return true;
}

void traj_csv_free(traj_csv_t *t)
{
    free(t->points);
    memset(t, 0, sizeof *t);
}
