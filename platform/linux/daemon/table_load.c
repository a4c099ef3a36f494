/* table_load.c — load, protect, validate and match the gain table (see table_load.h). */
#include "table_load.h"

#include <errno.h>
#include <stdio.h>
#include <string.h>
#include <sys/mman.h>
#include <unistd.h>

static size_t page_round_up(size_t n)
{
    const long page = sysconf(_SC_PAGESIZE);
    const size_t p = page > 0 ? (size_t)page : 4096u;
    return (n + p - 1u) / p * p;
}

/** Copy the source's bytes into a fresh mapping and make it read-only. */
static daemon_table_load_status_t protect_copy(const table_source_t *src, daemon_table_image_t *img,
                                               const char *spec, char *err, size_t err_len)
{
    img->map_bytes = page_round_up(src->len);
    void *map = mmap(NULL, img->map_bytes, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS,
                     -1, 0);
    if (map == MAP_FAILED) {
        (void)snprintf(err, err_len, "table: %s: mmap: %s", spec, strerror(errno));
        return TABLE_LOAD_SYSTEM;
    }
    img->map = map;
    memcpy(map, src->bytes, src->len);
    if (mprotect(map, img->map_bytes, PROT_READ) != 0) {
        (void)snprintf(err, err_len, "table: %s: mprotect: %s", spec, strerror(errno));
        return TABLE_LOAD_SYSTEM;
    }
    return TABLE_LOAD_OK;
}

daemon_table_load_status_t table_load(const char *spec, const vehicle_file_t *vf,
                                      daemon_table_image_t *out, char *err, size_t err_len)
{
    daemon_table_image_t img;
    memset(&img, 0, sizeof img);
    table_source_t src;
    char why[400];
    if (!table_source_load(spec, &src, why, sizeof why)) {
        (void)snprintf(err, err_len, "table: %s", why);
        *out = img;
        return TABLE_LOAD_BAD_SOURCE;
    }
    img.kind = src.kind;
    if (src.kind == TABLE_SOURCE_KIND_SLOT) {
        (void)snprintf(img.origin, sizeof img.origin, "slot %c, sequence %u%s",
                       src.slot_index == 0 ? 'A' : 'B', (unsigned)src.slot_sequence,
                       src.slot_fallback ? ", newer slot invalid" : "");
    } else {
        (void)snprintf(img.origin, sizeof img.origin, "%s", table_source_kind_name(src.kind));
    }
    daemon_table_load_status_t status = protect_copy(&src, &img, spec, err, err_len);
    if (status == TABLE_LOAD_OK) {
        /* the view must point into the protected copy; the source already validated these
         * exact bytes, so this second open cannot fail unless memory is corrupt */
        const lat_table_status_t ts = lat_table_open(&img.table, img.map, src.len);
        if (ts != LAT_TABLE_OK) {
            (void)snprintf(err, err_len, "table: %s: %s after copy", spec,
                           lat_table_status_name(ts));
            status = TABLE_LOAD_BAD_SOURCE;
        }
    }
    table_source_release(&src);
    if (status == TABLE_LOAD_OK && !vehicle_file_matches_table(vf, &img.table, why, sizeof why)) {
        (void)snprintf(err, err_len, "table: %s was solved for another vehicle or Q/R: %s", spec,
                       why);
        status = TABLE_LOAD_MISMATCH;
    }
    if (status != TABLE_LOAD_OK) {
        table_image_release(&img);
    }
    *out = img;
    return status;
}

void table_image_release(daemon_table_image_t *img)
{
    if (img->map != NULL) {
        munmap(img->map, img->map_bytes);
    }
    memset(img, 0, sizeof *img);
}
