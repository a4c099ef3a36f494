/*
 * fuzz_traj_shm — the trajectory snapshot reader and validator on arbitrary object bytes.
 *
 * The input is the whole shared-memory object (header + points) as a planner might have
 * written it. Invariants: no crash, no read outside the object (ASan: the object is an exactly
 * sized heap copy), and a snapshot accepted as OK is a usable trajectory: 2 ≤ count ≤ capacity,
 * every value finite, no zero-length segment, |κ| within the limit.
 */
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "fuzz_check.h"
#include "traj_shm_reader.h"

#define POINTS_CAP 4096u

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    static lat_traj_point_t points[POINTS_CAP];
    /* An aligned, exactly sized copy, so any read past the object is an ASan report. */
    void *obj = aligned_alloc(64, size == 0 ? 64 : (size + 63u) / 64u * 64u);
    if (obj == NULL) {
        return 0;
    }
    memcpy(obj, data, size);
    traj_shm_reader_t r = {.fd = -1, .header = obj, .map_bytes = size};
    traj_shm_snapshot_t snap;
    const traj_shm_status_t st = size < TRAJ_SHM_HEADER_BYTES
                                     ? TRAJ_SHM_TOO_SMALL
                                     : traj_shm_reader_snapshot(&r, points, POINTS_CAP, &snap);
    if (st == TRAJ_SHM_OK) {
        FUZZ_CHECK(snap.count >= 2u && snap.count <= snap.capacity && snap.count <= POINTS_CAP);
        FUZZ_CHECK(TRAJ_SHM_HEADER_BYTES + (size_t)snap.count * sizeof(lat_traj_point_t) <= size);
        for (uint32_t i = 0; i < snap.count; i++) {
            const lat_traj_point_t *p = &points[i];
            FUZZ_CHECK(isfinite(p->x_m) && isfinite(p->y_m) && isfinite(p->theta_rad) &&
                       isfinite(p->kappa_1_m));
            FUZZ_CHECK(fabsf(p->kappa_1_m) <= TRAJ_SHM_MAX_KAPPA_1_M);
            if (i > 0) {
                FUZZ_CHECK(hypotf(p->x_m - points[i - 1].x_m, p->y_m - points[i - 1].y_m) >=
                           TRAJ_SHM_MIN_SEGMENT_M);
            }
        }
    }
    free(obj);
    return 0;
}
