/*
 * traj_csv.h — a trajectory CSV file (map frame) as a lat_traj_t, for the host tools.
 *
 * Format: a header line `x,y,theta,kappa`, then one point per line (metres, rad, 1/m, map frame,
 * as `latctl-traj gen` writes). The local origin is the first point rounded to the nearest mm,
 * the same rule latctl-traj publish uses for shared memory, so a tool that loads the CSV and a
 * daemon that read the shm see bit-identical float32 points.
 */
#ifndef TRAJ_CSV_H
#define TRAJ_CSV_H

#include <stdbool.h>
#include <stddef.h>

#include "lat_types.h"

typedef struct {
    lat_traj_point_t *points; /**< owned, heap */
    lat_traj_t view;          /**< points into `points` */
} traj_csv_t;

/**
 * Read `path` into `out` (id = `id`). False with one line in err (naming the file and line) when
 * the file cannot be read, the header is wrong, a value is not a finite number, or there are
 * fewer than 2 points. Cost: O(points), one heap buffer.
 */
bool traj_csv_load(const char *path, uint32_t id, traj_csv_t *out, char *err, size_t err_len);

/** Free what traj_csv_load allocated (idempotent). */
void traj_csv_free(traj_csv_t *t);

#endif /* TRAJ_CSV_H */
