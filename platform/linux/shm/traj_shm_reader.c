/* traj_shm_reader.c — seqlock snapshots of the trajectory shm object (see traj_shm_reader.h). */
#include "traj_shm_reader.h"

#include <errno.h>
#include <fcntl.h>
#include <string.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

#include "traj_shm_seqlock.h"

void traj_shm_reader_close(traj_shm_reader_t *r)
{
    if (r->header != NULL) {
        (void)munmap((void *)(uintptr_t)r->header, r->map_bytes);
    }
    if (r->fd >= 0) {
        (void)close(r->fd);
    }
    *r = (traj_shm_reader_t){.fd = -1, .header = NULL, .map_bytes = 0, .torn_copies = 0};
}

/* Map the whole object as it is now; the old mapping (if any) is released after success. */
static traj_shm_status_t map_object(traj_shm_reader_t *r)
{
    struct stat st;
    if (fstat(r->fd, &st) != 0) {
        return TRAJ_SHM_SYS_ERROR;
    }
    if (st.st_size < (off_t)TRAJ_SHM_HEADER_BYTES) {
        return TRAJ_SHM_TOO_SMALL;
    }
    const size_t bytes = (size_t)st.st_size;
    void *const map = mmap(NULL, bytes, PROT_READ, MAP_SHARED, r->fd, 0);
    if (map == MAP_FAILED) {
        return TRAJ_SHM_SYS_ERROR;
    }
    if (r->header != NULL) {
        (void)munmap((void *)(uintptr_t)r->header, r->map_bytes);
    }
    r->header = map;
    r->map_bytes = bytes;
    return TRAJ_SHM_OK;
}

traj_shm_status_t traj_shm_reader_open(traj_shm_reader_t *r, const char *name)
{
    *r = (traj_shm_reader_t){.fd = -1, .header = NULL, .map_bytes = 0, .torn_copies = 0};
    r->fd = shm_open(name, O_RDONLY, 0);
    if (r->fd < 0) {
        return errno == ENOENT ? TRAJ_SHM_NO_OBJECT : TRAJ_SHM_SYS_ERROR;
    }
    const traj_shm_status_t st = map_object(r);
    if (st != TRAJ_SHM_OK) {
        const int saved = errno;
        traj_shm_reader_close(r);
        errno = saved;
    }
    return st;
}

uint64_t traj_shm_reader_seq(const traj_shm_reader_t *r)
{
    return traj_shm_seq_load(r->header, memory_order_acquire);
}

static uint32_t min_u32(uint32_t a, uint32_t b)
{
    return a < b ? a : b;
}

/* Points the current mapping covers. */
static uint32_t mapped_capacity(const traj_shm_reader_t *r)
{
    const size_t points = (r->map_bytes - TRAJ_SHM_HEADER_BYTES) / sizeof(lat_traj_point_t);
    return points > TRAJ_SHM_MAX_CAPACITY ? TRAJ_SHM_MAX_CAPACITY : (uint32_t)points;
}

/*
 * One seqlock read: copy the header and up to points_cap points, then confirm the sequence did
 * not move. Every length used for copying is clamped to what is mapped and what the caller
 * has, so a torn header can make a copy wrong but never out of bounds.
 */
static bool copy_consistent(traj_shm_reader_t *r, traj_shm_header_t *hdr,
                            lat_traj_point_t *points, uint32_t points_cap)
{
    /* Wait out a write in progress with cheap loads, then copy at once: the gap between two
     * back-to-back writes is the reader's only chance, so it must not be spent retrying. */
    uint64_t s1 = traj_shm_seq_load(r->header, memory_order_acquire);
    for (unsigned spin = 0; (s1 & 1u) != 0u && spin < TRAJ_SHM_SPIN_LOADS; ++spin) {
        s1 = traj_shm_seq_load(r->header, memory_order_acquire);
    }
    if ((s1 & 1u) != 0u) {
        return false;
    }
    (void)memcpy(hdr, r->header, sizeof *hdr);
    const uint32_t n = min_u32(min_u32(hdr->count, points_cap), mapped_capacity(r));
    (void)memcpy(points, r->header->points, (size_t)n * sizeof *points);
    atomic_thread_fence(memory_order_acquire);
    const uint64_t s2 = traj_shm_seq_load(r->header, memory_order_relaxed);
    hdr->seq = s1;
    if (s1 != s2) {
        r->torn_copies++;
        return false;
    }
    return true;
}

traj_shm_status_t traj_shm_reader_snapshot(traj_shm_reader_t *r, lat_traj_point_t *points,
                                           uint32_t points_cap, traj_shm_snapshot_t *out)
{
    *out = (traj_shm_snapshot_t){0};
    traj_shm_header_t hdr;
    bool consistent = false;
    for (unsigned attempt = 0; attempt < TRAJ_SHM_SNAPSHOT_TRIES && !consistent; ++attempt) {
        consistent = copy_consistent(r, &hdr, points, points_cap);
        /* A consistent copy announcing more points than are mapped: the object grew. */
        if (consistent && hdr.capacity > mapped_capacity(r) &&
            hdr.capacity <= TRAJ_SHM_MAX_CAPACITY) {
            const traj_shm_status_t st = map_object(r);
            if (st != TRAJ_SHM_OK) {
                return st;
            }
            /* Still too small: keep this copy, the header check reports TOO_SMALL. */
            if (hdr.capacity <= mapped_capacity(r)) {
                consistent = copy_consistent(r, &hdr, points, points_cap);
            }
        }
    }
    if (!consistent) {
        return TRAJ_SHM_BUSY;
    }
    *out = (traj_shm_snapshot_t){.seq = hdr.seq,
                                 .count = hdr.count,
                                 .capacity = hdr.capacity,
                                 .publish_time_ns = hdr.publish_time_ns,
                                 .origin_x_mm = hdr.origin_x_mm,
                                 .origin_y_mm = hdr.origin_y_mm,
                                 .bad_index = 0};
    if (hdr.seq == 0u) {
        return TRAJ_SHM_EMPTY;
    }
    const traj_shm_status_t head = traj_shm_check_header(&hdr, r->map_bytes);
    if (head != TRAJ_SHM_OK) {
        return head;
    }
    if (hdr.count > points_cap) {
        return TRAJ_SHM_BUFFER_TOO_SMALL;
    }
    return traj_shm_check_points(points, hdr.count, &out->bad_index);
}
