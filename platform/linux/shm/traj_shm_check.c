/* traj_shm_check.c — header and content rules of a trajectory snapshot (see traj_shm_check.h). */
#include "traj_shm_check.h"

#include <math.h>
#include <string.h>

const char *traj_shm_status_name(traj_shm_status_t status)
{
    switch (status) {
    case TRAJ_SHM_OK:
        return "OK";
    case TRAJ_SHM_EMPTY:
        return "EMPTY";
    case TRAJ_SHM_BUSY:
        return "BUSY";
    case TRAJ_SHM_NO_OBJECT:
        return "NO_OBJECT";
    case TRAJ_SHM_SYS_ERROR:
        return "SYS_ERROR";
    case TRAJ_SHM_TOO_SMALL:
        return "TOO_SMALL";
    case TRAJ_SHM_BAD_MAGIC:
        return "BAD_MAGIC";
    case TRAJ_SHM_BAD_VERSION:
        return "BAD_VERSION";
    case TRAJ_SHM_BAD_HEADER_BYTES:
        return "BAD_HEADER_BYTES";
    case TRAJ_SHM_BAD_CAPACITY:
        return "BAD_CAPACITY";
    case TRAJ_SHM_BAD_COUNT:
        return "BAD_COUNT";
    case TRAJ_SHM_BUFFER_TOO_SMALL:
        return "BUFFER_TOO_SMALL";
    case TRAJ_SHM_NONFINITE:
        return "NONFINITE";
    case TRAJ_SHM_ZERO_SEGMENT:
        return "ZERO_SEGMENT";
    case TRAJ_SHM_BAD_KAPPA:
        return "BAD_KAPPA";
    default:
        break;
    }
    return "?";
}

traj_shm_status_t traj_shm_check_header(const traj_shm_header_t *header, size_t object_bytes)
{
    if (memcmp(header->magic, TRAJ_SHM_MAGIC, sizeof header->magic) != 0) {
        return TRAJ_SHM_BAD_MAGIC;
    }
    if (header->version != TRAJ_SHM_VERSION) {
        return TRAJ_SHM_BAD_VERSION;
    }
    if (header->header_bytes != TRAJ_SHM_HEADER_BYTES) {
        return TRAJ_SHM_BAD_HEADER_BYTES;
    }
    if (header->capacity == 0u || header->capacity > TRAJ_SHM_MAX_CAPACITY) {
        return TRAJ_SHM_BAD_CAPACITY;
    }
    const size_t needed = TRAJ_SHM_HEADER_BYTES + (size_t)header->capacity * sizeof(lat_traj_point_t);
    if (needed > object_bytes) {
        return TRAJ_SHM_TOO_SMALL;
    }
    if (header->count < 2u || header->count > header->capacity) {
        return TRAJ_SHM_BAD_COUNT;
    }
    return TRAJ_SHM_OK;
}

static traj_shm_status_t fail_at(uint32_t index, uint32_t *bad_index, traj_shm_status_t status)
{
    if (bad_index != NULL) {
        *bad_index = index;
    }
    return status;
}

traj_shm_status_t traj_shm_check_points(const lat_traj_point_t *points, uint32_t count,
                                        uint32_t *bad_index)
{
    for (uint32_t i = 0; i < count; ++i) {
        const lat_traj_point_t *const p = &points[i];
        if (!isfinite(p->x_m) || !isfinite(p->y_m) || !isfinite(p->theta_rad) ||
            !isfinite(p->kappa_1_m)) {
            return fail_at(i, bad_index, TRAJ_SHM_NONFINITE);
        }
        if (fabsf(p->kappa_1_m) > TRAJ_SHM_MAX_KAPPA_1_M) {
            return fail_at(i, bad_index, TRAJ_SHM_BAD_KAPPA);
        }
        if (i > 0u) {
            const float dx = p->x_m - points[i - 1u].x_m;
            const float dy = p->y_m - points[i - 1u].y_m;
            if (dx * dx + dy * dy < TRAJ_SHM_MIN_SEGMENT_M * TRAJ_SHM_MIN_SEGMENT_M) {
                return fail_at(i, bad_index, TRAJ_SHM_ZERO_SEGMENT);
            }
        }
    }
    return TRAJ_SHM_OK;
}
