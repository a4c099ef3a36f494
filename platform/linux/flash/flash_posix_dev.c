/* flash_posix_dev.c — flash_dev_t over an MTD character device or an image file (see header). */
#include "flash_posix_dev.h"

#include <errno.h>
#include <fcntl.h>
#include <mtd/mtd-user.h>
#include <stdio.h>
#include <string.h>
#include <sys/ioctl.h>
#include <sys/stat.h>
#include <unistd.h>

enum { MIN_IMAGE_BYTES = 2048, FILL_CHUNK_BYTES = 4096 };

static bool posix_fail(flash_posix_t *d, const char *call)
{
    if (d->last_call == NULL) {
        d->last_errno = errno;
        d->last_call = call;
    }
    return false;
}

static bool posix_read(void *ctx, uint32_t offset, void *buf, uint32_t len)
{
    flash_posix_t *const d = ctx;
    uint8_t *p = buf;
    uint32_t done = 0;
    while (done < len) {
        const ssize_t n = pread(d->fd, &p[done], len - done, (off_t)(offset + done));
        if (n < 0 && errno == EINTR) {
            continue;
        }
        if (n <= 0) {
            if (n == 0) {
                errno = EIO; /* past the end: the geometry said this byte exists */
            }
            return posix_fail(d, "pread");
        }
        done += (uint32_t)n;
    }
    return true;
}

static bool posix_write(void *ctx, uint32_t offset, const void *buf, uint32_t len)
{
    flash_posix_t *const d = ctx;
    const uint8_t *p = buf;
    uint32_t done = 0;
    while (done < len) {
        const ssize_t n = pwrite(d->fd, &p[done], len - done, (off_t)(offset + done));
        if (n < 0 && errno == EINTR) {
            continue;
        }
        if (n <= 0) {
            if (n == 0) {
                errno = ENOSPC;
            }
            return posix_fail(d, "pwrite");
        }
        done += (uint32_t)n;
    }
    return true;
}

static bool fill_erased(flash_posix_t *d, uint32_t offset, uint32_t len)
{
    uint8_t ff[FILL_CHUNK_BYTES];
    (void)memset(ff, FLASH_ERASED_BYTE, sizeof ff);
    uint32_t done = 0;
    while (done < len) {
        const uint32_t n = len - done < FILL_CHUNK_BYTES ? len - done : FILL_CHUNK_BYTES;
        if (!posix_write(d, offset + done, ff, n)) {
            return false;
        }
        done += n;
    }
    return true;
}

static bool posix_erase(void *ctx, uint32_t offset, uint32_t len)
{
    flash_posix_t *const d = ctx;
    if (!d->is_mtd) {
        return fill_erased(d, offset, len);
    }
    struct erase_info_user ei = {.start = offset, .length = len};
    if (ioctl(d->fd, MEMERASE, &ei) != 0) {
        return posix_fail(d, "MEMERASE");
    }
    return true;
}

static bool open_mtd(flash_posix_t *d, bool writable, char *err, size_t err_len)
{
    struct mtd_info_user info;
    if (ioctl(d->fd, MEMGETINFO, &info) != 0) {
        (void)snprintf(err, err_len, "MEMGETINFO: %s (a character device that is not MTD?)",
                       strerror(errno));
        return false;
    }
    if (writable && (info.flags & MTD_WRITEABLE) == 0u) {
        (void)snprintf(err, err_len, "MTD device is read-only (flags 0x%x)", info.flags);
        return false;
    }
    d->is_mtd = true;
    d->mtd_type = info.type;
    d->dev.size_bytes = info.size;
    d->dev.erase_bytes = info.erasesize;
    d->dev.write_bytes = info.writesize == 0u ? 1u : info.writesize;
    return true;
}

static bool open_image(flash_posix_t *d, off_t size, char *err, size_t err_len)
{
    if (size < MIN_IMAGE_BYTES || size > (off_t)UINT32_MAX || size % 2 != 0) {
        (void)snprintf(err, err_len, "image file is %lld bytes: need an even size from %d to %u",
                       (long long)size, MIN_IMAGE_BYTES, UINT32_MAX - 1u);
        return false;
    }
    d->dev.size_bytes = (uint32_t)size;
    d->dev.erase_bytes = (uint32_t)size / 2u;
    d->dev.write_bytes = 1u;
    return true;
}

static bool create_image(flash_posix_t *d, const char *path, uint32_t bytes, char *err,
                         size_t err_len)
{
    d->fd = open(path, O_RDWR | O_CREAT | O_EXCL | O_CLOEXEC,
                 S_IRUSR | S_IWUSR | S_IRGRP | S_IROTH);
    if (d->fd < 0) {
        (void)snprintf(err, err_len, "create %s: %s", path, strerror(errno));
        return false;
    }
    if (!fill_erased(d, 0, bytes)) {
        (void)snprintf(err, err_len, "create %s: %s", path, strerror(d->last_errno));
        (void)unlink(path); /* a half-filled image would later pass for a flash image */
        return false;
    }
    return true;
}

bool flash_posix_open(flash_posix_t *out, const char *path, bool writable, uint32_t create_bytes,
                      char *err, size_t err_len)
{
    (void)memset(out, 0, sizeof *out);
    out->fd = -1;
    out->dev = (flash_dev_t){
        .ctx = out, .read = posix_read, .erase = posix_erase, .write = posix_write,
    };
    struct stat st;
    const bool exists = stat(path, &st) == 0;
    if (!exists && !(errno == ENOENT && create_bytes > 0u)) {
        (void)snprintf(err, err_len, "%s: %s", path, strerror(errno));
        return false;
    }
    if (!exists) {
        if (!open_image(out, (off_t)create_bytes, err, err_len) ||
            !create_image(out, path, create_bytes, err, err_len)) {
            (void)flash_posix_close(out); /* the open error is the one to report */
            return false;
        }
        return true;
    }
    out->fd = open(path, (writable ? O_RDWR : O_RDONLY) | O_CLOEXEC);
    if (out->fd < 0) {
        (void)snprintf(err, err_len, "open %s: %s", path, strerror(errno));
        return false;
    }
    bool ok;
    if (S_ISCHR(st.st_mode)) {
        ok = open_mtd(out, writable, err, err_len);
    } else if (S_ISREG(st.st_mode)) {
        ok = open_image(out, st.st_size, err, err_len);
    } else {
        (void)snprintf(err, err_len, "%s is neither an MTD character device nor a regular file",
                       path);
        ok = false;
    }
    if (!ok) {
        (void)flash_posix_close(out); /* the open error is the one to report */
    }
    return ok;
}

bool flash_posix_close(flash_posix_t *dev)
{
    if (dev->fd < 0) {
        return true;
    }
    const int rc = close(dev->fd);
    dev->fd = -1;
    return rc == 0;
}

void flash_posix_describe_error(const flash_posix_t *dev, char *buf, size_t len)
{
    if (dev->last_call == NULL) {
        (void)snprintf(buf, len, "no device error recorded");
    } else {
        (void)snprintf(buf, len, "%s: %s", dev->last_call, strerror(dev->last_errno));
    }
}
