/* traj_shm_writer.c — create/grow the trajectory shm object and publish under the seqlock. */
#include "traj_shm_writer.h"

#include <errno.h>
#include <fcntl.h>
#include <string.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

#include "traj_shm_seqlock.h"

static size_t object_bytes(uint32_t capacity)
{
    return TRAJ_SHM_HEADER_BYTES + (size_t)capacity * sizeof(lat_traj_point_t);
}

void traj_shm_writer_close(traj_shm_writer_t *w)
{
    if (w->header != NULL) {
        (void)munmap(w->header, w->map_bytes);
    }
    if (w->fd >= 0) {
        (void)close(w->fd);
    }
    *w = (traj_shm_writer_t){.fd = -1, .header = NULL, .map_bytes = 0};
}

static traj_shm_status_t writer_fail(traj_shm_writer_t *w)
{
    const int saved = errno;
    traj_shm_writer_close(w);
    errno = saved;
    return TRAJ_SHM_SYS_ERROR;
}

/* An object whose header we can continue: ours, and its capacity backed by its size. */
static bool header_reusable(const traj_shm_header_t *h, size_t bytes)
{
    return memcmp(h->magic, TRAJ_SHM_MAGIC, sizeof h->magic) == 0 &&
           h->version == TRAJ_SHM_VERSION && h->header_bytes == TRAJ_SHM_HEADER_BYTES &&
           h->capacity > 0u && h->capacity <= TRAJ_SHM_MAX_CAPACITY &&
           object_bytes(h->capacity) <= bytes;
}

traj_shm_status_t traj_shm_writer_open(traj_shm_writer_t *w, const char *name, uint32_t capacity)
{
    *w = (traj_shm_writer_t){.fd = -1, .header = NULL, .map_bytes = 0};
    if (capacity == 0u || capacity > TRAJ_SHM_MAX_CAPACITY) {
        return TRAJ_SHM_BAD_CAPACITY;
    }
    w->fd = shm_open(name, O_RDWR | O_CREAT, S_IRUSR | S_IWUSR | S_IRGRP | S_IROTH);
    if (w->fd < 0) {
        return writer_fail(w);
    }
    struct stat st;
    if (fstat(w->fd, &st) != 0) {
        return writer_fail(w);
    }
    const size_t old_bytes = (size_t)st.st_size;
    const size_t new_bytes = old_bytes > object_bytes(capacity) ? old_bytes : object_bytes(capacity);
    /* Grow before anyone can read the larger capacity; never shrink (readers would SIGBUS). */
    if (new_bytes > old_bytes && ftruncate(w->fd, (off_t)new_bytes) != 0) {
        return writer_fail(w);
    }
    void *const map = mmap(NULL, new_bytes, PROT_READ | PROT_WRITE, MAP_SHARED, w->fd, 0);
    if (map == MAP_FAILED) {
        return writer_fail(w);
    }
    w->header = map;
    w->map_bytes = new_bytes;
    traj_shm_header_t *const h = w->header;
    const size_t usable_points = (new_bytes - TRAJ_SHM_HEADER_BYTES) / sizeof(lat_traj_point_t);
    const uint32_t new_capacity =
        usable_points > TRAJ_SHM_MAX_CAPACITY ? TRAJ_SHM_MAX_CAPACITY : (uint32_t)usable_points;
    if (header_reusable(h, old_bytes)) {
        if (new_capacity != h->capacity) {
            /* A capacity change is an update like any other, so readers see it whole. */
            const uint64_t busy = traj_shm_write_begin(h);
            h->capacity = new_capacity;
            traj_shm_write_end(h, busy);
        }
        return TRAJ_SHM_OK;
    }
    /* New (all zero after ftruncate) or foreign content: start afresh, seq 0 = never published. */
    (void)memset(h, 0, TRAJ_SHM_HEADER_BYTES);
    (void)memcpy(h->magic, TRAJ_SHM_MAGIC, sizeof h->magic);
    h->version = (uint16_t)TRAJ_SHM_VERSION;
    h->header_bytes = (uint16_t)TRAJ_SHM_HEADER_BYTES;
    h->capacity = new_capacity;
    atomic_thread_fence(memory_order_release);
    return TRAJ_SHM_OK;
}

uint32_t traj_shm_writer_capacity(const traj_shm_writer_t *w)
{
    return w->header->capacity;
}

traj_shm_status_t traj_shm_writer_publish(traj_shm_writer_t *w, const lat_traj_point_t *points,
                                          uint32_t count, int32_t origin_x_mm, int32_t origin_y_mm,
                                          int64_t publish_time_ns)
{
    traj_shm_header_t *const h = w->header;
    if (count > h->capacity) {
        return TRAJ_SHM_BAD_COUNT;
    }
    const uint64_t busy = traj_shm_write_begin(h);
    h->count = count;
    h->publish_time_ns = publish_time_ns;
    h->origin_x_mm = origin_x_mm;
    h->origin_y_mm = origin_y_mm;
    (void)memcpy(h->points, points, (size_t)count * sizeof *points);
    traj_shm_write_end(h, busy);
    return TRAJ_SHM_OK;
}

traj_shm_status_t traj_shm_unlink(const char *name)
{
    if (shm_unlink(name) == 0) {
        return TRAJ_SHM_OK;
    }
    return errno == ENOENT ? TRAJ_SHM_NO_OBJECT : TRAJ_SHM_SYS_ERROR;
}
