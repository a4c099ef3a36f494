/* table_source.c — "builtin", a table file or A/B slots → validated table bytes (see header). */
#include "table_source.h"

#include <errno.h>
#include <fcntl.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "builtin_table.h"
#include "flash_posix_dev.h"
#include "flash_slots.h"

enum {
    MAGIC_BYTES = 4,
    OFF_TOTAL_BYTES = 8,
    MAX_FILE_BYTES = 16 * 1024 * 1024, /* far above any grid; bounds the allocation */
};

static bool open_table(table_source_t *out, const char *spec, char *err, size_t err_len)
{
    const lat_table_status_t st = lat_table_open(&out->table, out->bytes, out->len);
    if (st != LAT_TABLE_OK) {
        (void)snprintf(err, err_len, "%s: %s", spec, lat_table_status_name(st));
        return false;
    }
    return true;
}

static bool load_builtin(table_source_t *out, char *err, size_t err_len)
{
    const uint8_t *const p = &latctl_builtin_table[OFF_TOTAL_BYTES];
    const uint32_t total = (uint32_t)p[0] | (uint32_t)p[1] << 8 | (uint32_t)p[2] << 16 |
                           (uint32_t)p[3] << 24;
    out->kind = TABLE_SOURCE_KIND_BUILTIN;
    out->bytes = latctl_builtin_table;
    /* a header claiming more than the section holds is refused by lat_table_open as a size error */
    const uint32_t capacity = (uint32_t)LATCTL_BUILTIN_TABLE_CAPACITY;
    out->len = total <= capacity ? (size_t)total : (size_t)capacity;
    return open_table(out, TABLE_SOURCE_BUILTIN, err, err_len);
}

static bool read_whole(int fd, uint8_t *buf, size_t len)
{
    size_t done = 0;
    while (done < len) {
        const ssize_t n = read(fd, &buf[done], len - done);
        if (n < 0 && errno == EINTR) {
            continue;
        }
        if (n <= 0) {
            if (n == 0) {
                errno = EIO; /* the file shrank under us */
            }
            return false;
        }
        done += (size_t)n;
    }
    return true;
}

static bool load_file(table_source_t *out, const char *path, int fd, size_t size, char *err,
                      size_t err_len)
{
    if (size > MAX_FILE_BYTES) {
        (void)snprintf(err, err_len, "%s: %zu bytes is too large for a gain table", path, size);
        return false;
    }
    uint8_t *const buf = malloc(size == 0u ? 1u : size);
    if (buf == NULL) {
        (void)snprintf(err, err_len, "%s: out of memory", path);
        return false;
    }
    out->owned = buf;
    if (lseek(fd, 0, SEEK_SET) != 0 || !read_whole(fd, buf, size)) {
        (void)snprintf(err, err_len, "read %s: %s", path, strerror(errno));
        return false;
    }
    out->kind = TABLE_SOURCE_KIND_FILE;
    out->bytes = buf;
    out->len = size;
    return open_table(out, path, err, err_len);
}

/* Try one valid slot: copy its payload and validate it as a table. */
static bool load_slot(table_source_t *out, flash_posix_t *dev, const flash_slots_t *scan,
                      uint32_t index, char *why, size_t why_len)
{
    static const char slot_names[FLASH_SLOT_COUNT] = {'A', 'B'};
    const uint32_t n = scan->slot[index].payload_bytes;
    uint8_t *const buf = malloc(n);
    if (buf == NULL) {
        (void)snprintf(why, why_len, "out of memory");
        return false;
    }
    const flash_status_t fs = flash_slots_read_payload(&dev->dev, scan, index, buf, n);
    const lat_table_status_t ts =
        fs == FLASH_OK ? lat_table_open(&out->table, buf, n) : LAT_TABLE_ERR_SIZE;
    if (fs != FLASH_OK || ts != LAT_TABLE_OK) {
        (void)snprintf(why, why_len, "slot %c: %s", slot_names[index],
                       fs != FLASH_OK ? flash_status_name(fs) : lat_table_status_name(ts));
        free(buf);
        return false;
    }
    out->owned = buf;
    out->bytes = buf;
    out->len = n;
    out->kind = TABLE_SOURCE_KIND_SLOT;
    out->slot_index = index;
    out->slot_sequence = scan->slot[index].sequence;
    return true;
}

static bool load_slots(table_source_t *out, const char *path, char *err, size_t err_len)
{
    flash_posix_t dev;
    if (!flash_posix_open(&dev, path, false, 0, err, err_len)) {
        return false;
    }
    flash_slots_t scan;
    const flash_status_t st = flash_slots_scan(&dev.dev, &scan);
    bool ok = false;
    if (st == FLASH_OK) {
        const uint32_t newest = scan.active;
        const uint32_t other = 1u - newest;
        char why[128];
        ok = load_slot(out, &dev, &scan, newest, why, sizeof why);
        if (!ok && scan.slot[other].state == FLASH_SLOT_VALID) {
            char why_other[128];
            ok = load_slot(out, &dev, &scan, other, why_other, sizeof why_other);
            out->slot_fallback = ok;
            if (!ok) {
                (void)snprintf(err, err_len, "%s: %s; %s", path, why, why_other);
            }
        } else if (!ok) {
            (void)snprintf(err, err_len, "%s: %s", path, why);
        } else {
            /* the newest slot loaded */
        }
    } else if (st == FLASH_ERR_NO_VALID_SLOT) {
        (void)snprintf(err, err_len, "%s: no valid slot (A: %s, B: %s)", path,
                       flash_slot_state_name(scan.slot[0].state),
                       flash_slot_state_name(scan.slot[1].state));
    } else {
        char io[96];
        flash_posix_describe_error(&dev, io, sizeof io);
        (void)snprintf(err, err_len, "%s: %s (%s)", path, flash_status_name(st), io);
    }
    if (!flash_posix_close(&dev) && ok) {
        (void)snprintf(err, err_len, "close %s: %s", path, strerror(errno));
        table_source_release(out);
        ok = false;
    }
    return ok;
}

bool table_source_load(const char *spec, table_source_t *out, char *err, size_t err_len)
{
    (void)memset(out, 0, sizeof *out);
    bool ok;
    if (strcmp(spec, TABLE_SOURCE_BUILTIN) == 0) {
        ok = load_builtin(out, err, err_len);
    } else {
        const int fd = open(spec, O_RDONLY | O_CLOEXEC);
        struct stat st;
        if (fd < 0 || fstat(fd, &st) != 0) {
            (void)snprintf(err, err_len, "%s: %s", spec, strerror(errno));
            if (fd >= 0) {
                (void)close(fd);
            }
            return false;
        }
        uint8_t magic[MAGIC_BYTES] = {0};
        const bool is_table_file = S_ISREG(st.st_mode) &&
                                   pread(fd, magic, sizeof magic, 0) == (ssize_t)sizeof magic &&
                                   memcmp(magic, LAT_TABLE_MAGIC, MAGIC_BYTES) == 0;
        ok = is_table_file ? load_file(out, spec, fd, (size_t)st.st_size, err, err_len) : true;
        if (close(fd) != 0 && ok) {
            (void)snprintf(err, err_len, "close %s: %s", spec, strerror(errno));
            ok = false;
        }
        if (ok && !is_table_file) {
            ok = load_slots(out, spec, err, err_len);
            if (!ok && S_ISREG(st.st_mode)) {
                /* a table file with a damaged start would otherwise read as a bad slot image;
                 * the slot reason without its "SPEC: " prefix, so a long path fits once */
                char as_image[256];
                (void)snprintf(as_image, sizeof as_image, "%s", err);
                const size_t n = strlen(spec);
                const bool prefixed = strncmp(as_image, spec, n) == 0 && as_image[n] == ':' &&
                                      as_image[n + 1u] == ' ';
                (void)snprintf(err, err_len,
                               "%s: not a gain table (no \"%s\" magic) nor a slot image (%s)", spec,
                               LAT_TABLE_MAGIC, prefixed ? &as_image[n + 2u] : as_image);
            }
        }
    }
    if (!ok) {
        table_source_release(out);
    }
    return ok;
}

void table_source_release(table_source_t *src)
{
    free(src->owned);
    (void)memset(src, 0, sizeof *src);
}

const char *table_source_kind_name(table_source_kind_t kind)
{
    switch (kind) {
    case TABLE_SOURCE_KIND_BUILTIN: return "builtin";
    case TABLE_SOURCE_KIND_FILE: return "file";
    case TABLE_SOURCE_KIND_SLOT: return "slot";
    default: break;
    }
    return "unknown";
}
