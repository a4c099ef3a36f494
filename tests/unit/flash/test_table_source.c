/*
 * test_table_source.c — "builtin", table files and slot image files as table sources.
 *
 * usage: test_table_source BUILTIN.bin OTHER.bin SCRATCH_DIR
 *   BUILTIN.bin is what the built-in section must hold (the make rule also runs a copy of this
 *   program whose section was swapped with objcopy, passing the swapped-in table here); OTHER.bin
 *   is a second valid table. Both are read with stdio: the oracle is the files themselves.
 */
#include <errno.h>
#include <fcntl.h>
#include <stdbool.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cmocka.h>

#include "builtin_table.h"
#include "flash_posix_dev.h"
#include "flash_slots.h"
#include "libc_fault.h"
#include "table_source.h"

enum { MAX_TABLE = 65536, IMAGE_BYTES = 64 * 1024, SLOT_BYTES = IMAGE_BYTES / 2, HDR = 32 };

typedef struct {
    uint8_t bytes[MAX_TABLE];
    size_t len;
    const char *path;
} table_file_t;

static table_file_t builtin_expected, other;
static const char *scratch;
static char err[256];

/* Outside any cmocka test, so failures are reported by hand. */
static bool read_table_file(table_file_t *t, const char *path)
{
    FILE *const f = fopen(path, "rb");
    if (f == NULL) {
        fprintf(stderr, "%s: %s\n", path, strerror(errno));
        return false;
    }
    t->len = fread(t->bytes, 1, sizeof t->bytes, f);
    const bool whole = feof(f) && !ferror(f);
    if (fclose(f) != 0 || !whole || t->len == 0u) {
        fprintf(stderr, "%s: empty, unreadable or larger than %d bytes\n", path, MAX_TABLE);
        return false;
    }
    t->path = path;
    return true;
}

static const char *scratch_path(const char *name)
{
    static char path[512];
    snprintf(path, sizeof path, "%s/%s", scratch, name);
    return path;
}

static void write_file(const char *path, const uint8_t *bytes, size_t len)
{
    FILE *const f = fopen(path, "wb");
    assert_non_null(f);
    assert_int_equal(fwrite(bytes, 1, len, f), len);
    assert_int_equal(fclose(f), 0);
}

static void poke_file(const char *path, long offset, uint8_t xor_mask)
{
    const int fd = open(path, O_RDWR);
    assert_true(fd >= 0);
    uint8_t b;
    assert_int_equal(pread(fd, &b, 1, offset), 1);
    b ^= xor_mask;
    assert_int_equal(pwrite(fd, &b, 1, offset), 1);
    assert_int_equal(close(fd), 0);
}

/* A fresh erased image file holding the given payloads, written in order through flash_slots. */
static const char *image_with(const uint8_t *const *payloads, const size_t *lens, size_t n)
{
    const char *const path = scratch_path("slots.img");
    (void)unlink(path);
    flash_posix_t dev;
    assert_true(flash_posix_open(&dev, path, true, IMAGE_BYTES, err, sizeof err));
    for (size_t i = 0; i < n; i++) {
        assert_int_equal(flash_slots_write(&dev.dev, payloads[i], (uint32_t)lens[i], NULL),
                         FLASH_OK);
    }
    assert_true(flash_posix_close(&dev));
    return path;
}

static void assert_loaded(const table_source_t *s, const table_file_t *expected)
{
    assert_int_equal(s->len, expected->len);
    assert_memory_equal(s->bytes, expected->bytes, expected->len);
    assert_true(s->table.n_rows > 0u);
    assert_ptr_equal(s->table.bytes, s->bytes);
}

static void test_builtin_is_the_expected_table_in_place(void **state)
{
    (void)state;
    table_source_t s;
    assert_true(table_source_load("builtin", &s, err, sizeof err));
    assert_int_equal(s.kind, TABLE_SOURCE_KIND_BUILTIN);
    assert_ptr_equal(s.bytes, latctl_builtin_table); /* not copied: read from the section */
    assert_null(s.owned);
    assert_loaded(&s, &builtin_expected);
    for (size_t i = s.len; i < LATCTL_BUILTIN_TABLE_CAPACITY; i++) {
        assert_int_equal(latctl_builtin_table[i], 0);
    }
    table_source_release(&s);
}

static void test_plain_table_file(void **state)
{
    (void)state;
    table_source_t s;
    assert_true(table_source_load(other.path, &s, err, sizeof err));
    assert_int_equal(s.kind, TABLE_SOURCE_KIND_FILE);
    assert_loaded(&s, &other);
    table_source_release(&s);
    table_source_release(&s); /* twice is harmless */
}

static void test_slot_image_newest_valid_slot_then_fallback(void **state)
{
    (void)state;
    const uint8_t *const p[] = {builtin_expected.bytes, other.bytes};
    const size_t n[] = {builtin_expected.len, other.len};
    const char *const img = image_with(p, n, 2);
    table_source_t s;
    assert_true(table_source_load(img, &s, err, sizeof err));
    assert_int_equal(s.kind, TABLE_SOURCE_KIND_SLOT);
    assert_int_equal(s.slot_index, 1);
    assert_int_equal(s.slot_sequence, 2);
    assert_false(s.slot_fallback);
    assert_loaded(&s, &other);
    table_source_release(&s);

    poke_file(img, SLOT_BYTES + HDR + 100, 0x01); /* one byte of B's payload */
    assert_true(table_source_load(img, &s, err, sizeof err));
    assert_int_equal(s.slot_index, 0);
    assert_int_equal(s.slot_sequence, 1);
    assert_loaded(&s, &builtin_expected);
    table_source_release(&s);

    poke_file(img, 9, 0x80); /* A's sequence number: header CRC now wrong */
    assert_false(table_source_load(img, &s, err, sizeof err));
    assert_non_null(strstr(err, "no valid slot"));
    assert_non_null(strstr(err, "A: bad header"));
    assert_non_null(strstr(err, "B: bad payload CRC"));
    assert_null(s.bytes);
}

static void test_newest_slot_not_a_table_falls_back_to_the_older(void **state)
{
    (void)state;
    static uint8_t junk[300];
    for (size_t i = 0; i < sizeof junk; i++) {
        junk[i] = (uint8_t)(i * 7u + 1u);
    }
    const uint8_t *const p[] = {other.bytes, junk};
    const size_t n[] = {other.len, sizeof junk};
    table_source_t s;
    assert_true(table_source_load(image_with(p, n, 2), &s, err, sizeof err));
    assert_int_equal(s.slot_index, 0);
    assert_true(s.slot_fallback);
    assert_loaded(&s, &other);
    table_source_release(&s);

    assert_false(table_source_load(image_with(p + 1, n + 1, 1), &s, err, sizeof err));
    assert_non_null(strstr(err, "slot A: "));
}

static void test_invalid_table_files_are_refused_with_the_reason(void **state)
{
    (void)state;
    static uint8_t bad[MAX_TABLE];
    memcpy(bad, other.bytes, other.len);
    bad[other.len - 10] ^= 0x04u; /* inside the last row */
    const char *const path = scratch_path("bad-crc.bin");
    write_file(path, bad, other.len);
    table_source_t s;
    assert_false(table_source_load(path, &s, err, sizeof err));
    assert_non_null(strstr(err, "CRC mismatch"));
    assert_null(s.owned);

    write_file(path, other.bytes, other.len - 1);
    assert_false(table_source_load(path, &s, err, sizeof err));
    assert_non_null(strstr(err, "bad size"));

    memcpy(bad, other.bytes, other.len);
    bad[0] ^= 0x01u; /* the magic: neither a table nor a slot image */
    write_file(path, bad, other.len);
    assert_false(table_source_load(path, &s, err, sizeof err));
    assert_non_null(strstr(err, "not a gain table (no \"LQRK\" magic)"));

    assert_false(table_source_load(scratch_path("missing.bin"), &s, err, sizeof err));
    assert_non_null(strstr(err, strerror(ENOENT)));
}

static void test_image_file_geometry(void **state)
{
    (void)state;
    flash_posix_t dev;
    const char *const path = scratch_path("geometry.img");
    (void)unlink(path);
    assert_true(flash_posix_open(&dev, path, true, IMAGE_BYTES, err, sizeof err));
    assert_false(dev.is_mtd);
    assert_int_equal(dev.dev.size_bytes, IMAGE_BYTES);
    assert_int_equal(dev.dev.erase_bytes, IMAGE_BYTES / 2);
    assert_int_equal(dev.dev.write_bytes, 1);
    assert_int_equal(flash_slots_slot_bytes(&dev.dev), SLOT_BYTES);
    uint8_t b[4];
    assert_true(dev.dev.read(dev.dev.ctx, IMAGE_BYTES - 4, b, 4));
    assert_int_equal(b[0] & b[1] & b[2] & b[3], 0xFF); /* created erased */
    assert_false(dev.dev.read(dev.dev.ctx, IMAGE_BYTES - 2, b, 4)); /* past the end */
    char io[128];
    flash_posix_describe_error(&dev, io, sizeof io);
    assert_non_null(strstr(io, "pread"));
    assert_true(flash_posix_close(&dev));

    write_file(path, builtin_expected.bytes, 3001); /* odd size: not a usable image */
    assert_false(flash_posix_open(&dev, path, false, 0, err, sizeof err));
    assert_non_null(strstr(err, "even size"));
    assert_false(flash_posix_open(&dev, scratch, false, 0, err, sizeof err));
    assert_non_null(strstr(err, "neither"));
}

static void expect_error(const char *got, const char *needle)
{
    if (strstr(got, needle) == NULL) {
        fail_msg("error \"%s\" lacks \"%s\"", got, needle);
    }
}

static void expect_open_error(const char *path, bool writable, uint32_t create_bytes,
                              const char *needle)
{
    flash_posix_t dev;
    assert_false(flash_posix_open(&dev, path, writable, create_bytes, err, sizeof err));
    expect_error(err, needle);
    assert_int_equal(dev.fd, -1); /* nothing left open */
    assert_true(flash_posix_close(&dev));
}

static void test_open_refuses_what_is_not_an_image_or_mtd(void **state)
{
    (void)state;
    char want[600];
    const char *const missing = scratch_path("missing.img");
    (void)snprintf(want, sizeof want, "%s: %s", missing, strerror(ENOENT));
    expect_open_error(missing, false, 0, want); /* not there and not to be created */

    write_file(scratch_path("plain"), other.bytes, 16);
    expect_open_error(scratch_path("plain/x.img"), true, IMAGE_BYTES, strerror(ENOTDIR));
    expect_open_error(scratch_path("no-folder/x.img"), true, IMAGE_BYTES, "create ");
    expect_error(err, "no-folder/x.img: No such file or directory");
    expect_open_error(scratch_path("odd.img"), true, 3001, "image file is 3001 bytes");
    assert_int_equal(access(scratch_path("odd.img"), F_OK), -1); /* nothing was created */
    const char *const huge = scratch_path("huge.img"); /* beyond 32-bit offsets: sparse */
    write_file(huge, other.bytes, 16);
    assert_int_equal(truncate(huge, 4294967298LL), 0);
    expect_open_error(huge, false, 0,
                      "image file is 4294967298 bytes: need an even size from 2048 to 4294967294");
    assert_int_equal(unlink(huge), 0);

    (void)snprintf(want, sizeof want, "open %s: %s", scratch, strerror(EISDIR));
    expect_open_error(scratch, true, 0, want); /* a folder opens for reading only */
    expect_open_error("/dev/null", false, 0,
                      "MEMGETINFO: Inappropriate ioctl for device (a character device that is not MTD?)");
}

static void test_a_failed_create_leaves_no_image(void **state)
{
    (void)state;
    const char *const path = scratch_path("half.img");
    (void)unlink(path);
    libc_fault_arm(LIBC_FAULT_PWRITE, 3, ENOSPC); /* the fourth 4 KiB block of 0xFF */
    char want[600];
    (void)snprintf(want, sizeof want, "create %s: %s", path, strerror(ENOSPC));
    expect_open_error(path, true, IMAGE_BYTES, want);
    assert_false(libc_fault_pending(LIBC_FAULT_PWRITE));
    assert_int_equal(access(path, F_OK), -1); /* a half-erased image would pass for one later */
}

static void expect_device_error(const flash_posix_t *dev, const char *want)
{
    char io[128];
    flash_posix_describe_error(dev, io, sizeof io);
    assert_string_equal(io, want);
}

static void test_device_io_errors_name_the_call(void **state)
{
    (void)state;
    const char *const path = scratch_path("io.img");
    (void)unlink(path);
    flash_posix_t dev;
    assert_true(flash_posix_open(&dev, path, true, IMAGE_BYTES, err, sizeof err));
    expect_device_error(&dev, "no device error recorded");

    /* an interrupted call is retried, not a failure */
    const uint8_t pattern[3] = {0x12, 0x34, 0x56};
    libc_fault_arm(LIBC_FAULT_PWRITE, 0, EINTR);
    assert_true(dev.dev.write(dev.dev.ctx, 100, pattern, sizeof pattern));
    assert_false(libc_fault_pending(LIBC_FAULT_PWRITE));
    uint8_t back[3] = {0};
    libc_fault_arm(LIBC_FAULT_PREAD, 0, EINTR);
    assert_true(dev.dev.read(dev.dev.ctx, 100, back, sizeof back));
    assert_false(libc_fault_pending(LIBC_FAULT_PREAD));
    assert_memory_equal(back, pattern, sizeof pattern);
    expect_device_error(&dev, "no device error recorded");

    /* pwrite writing nothing is a full medium; the first failure is the one kept */
    libc_fault_arm(LIBC_FAULT_PWRITE, 0, 0);
    assert_false(dev.dev.write(dev.dev.ctx, 0, pattern, sizeof pattern));
    libc_fault_arm(LIBC_FAULT_PREAD, 0, EIO);
    assert_false(dev.dev.read(dev.dev.ctx, 0, back, sizeof back));
    expect_device_error(&dev, "pwrite: No space left on device");
    assert_true(flash_posix_close(&dev));

    /* opened read-only: writing and erasing (0xFF written) fail in pwrite */
    assert_true(flash_posix_open(&dev, path, false, 0, err, sizeof err));
    assert_false(dev.dev.erase(dev.dev.ctx, 0, SLOT_BYTES));
    expect_device_error(&dev, "pwrite: Bad file descriptor");
    assert_true(flash_posix_close(&dev));
    assert_true(flash_posix_close(&dev)); /* twice is harmless */
    assert_true(flash_posix_open(&dev, path, false, 0, err, sizeof err));
    assert_false(dev.dev.write(dev.dev.ctx, 0, pattern, sizeof pattern));
    expect_device_error(&dev, "pwrite: Bad file descriptor");
    libc_fault_arm(LIBC_FAULT_CLOSE, 0, EIO);
    assert_false(flash_posix_close(&dev));
    assert_int_equal(dev.fd, -1);
}

static void expect_load_error(const char *spec, const char *needle)
{
    table_source_t s;
    assert_false(table_source_load(spec, &s, err, sizeof err));
    expect_error(err, needle);
    assert_null(s.owned);
    assert_null(s.bytes);
}

static void test_table_file_read_errors(void **state)
{
    (void)state;
    const char *const path = scratch_path("table.bin");
    write_file(path, other.bytes, other.len);
    char want[600];
    (void)snprintf(want, sizeof want, "read %s: %s", path, strerror(EIO));
    libc_fault_arm(LIBC_FAULT_READ, 0, EIO);
    expect_load_error(path, want);
    libc_fault_arm(LIBC_FAULT_READ, 0, 0); /* the file shrank after fstat */
    expect_load_error(path, want);
    libc_fault_arm(LIBC_FAULT_ALLOC, 0, ENOMEM);
    (void)snprintf(want, sizeof want, "%s: out of memory", path);
    expect_load_error(path, want);
    libc_fault_arm(LIBC_FAULT_CLOSE, 0, EIO); /* the table read, then close fails */
    (void)snprintf(want, sizeof want, "close %s: %s", path, strerror(EIO));
    expect_load_error(path, want);
    libc_fault_arm(LIBC_FAULT_READ, 0, EIO); /* both fail: the read is the error told */
    libc_fault_arm(LIBC_FAULT_CLOSE, 0, EIO);
    (void)snprintf(want, sizeof want, "read %s: %s", path, strerror(EIO));
    expect_load_error(path, want);
    assert_false(libc_fault_pending(LIBC_FAULT_CLOSE));

    /* fstat failing: the error, and the descriptor released (the next open gets its number) */
    const int probe = open(path, O_RDONLY);
    assert_true(probe >= 0);
    assert_int_equal(close(probe), 0);
    libc_fault_arm(LIBC_FAULT_FSTAT, 0, EIO);
    (void)snprintf(want, sizeof want, "%s: %s", path, strerror(EIO));
    expect_load_error(path, want);
    const int again = open(path, O_RDONLY);
    assert_int_equal(again, probe);
    assert_int_equal(close(again), 0);

    table_source_t s;
    libc_fault_arm(LIBC_FAULT_READ, 0, EINTR); /* retried */
    assert_true(table_source_load(path, &s, err, sizeof err));
    assert_false(libc_fault_pending(LIBC_FAULT_READ));
    assert_loaded(&s, &other);
    table_source_release(&s);

    /* more than any gain table, refused before it is read: a sparse file with the magic */
    const char *const big = scratch_path("big.bin");
    write_file(big, other.bytes, 16);
    assert_int_equal(truncate(big, 16 * 1024 * 1024 + 1), 0);
    (void)snprintf(want, sizeof want, "%s: 16777217 bytes is too large for a gain table", big);
    expect_load_error(big, want);
    assert_int_equal(unlink(big), 0);
}

static void test_slot_image_errors(void **state)
{
    (void)state;
    static uint8_t junk[300];
    memset(junk, 0x5A, sizeof junk);
    const uint8_t *const p[] = {junk, junk, other.bytes};
    const size_t n[] = {sizeof junk, sizeof junk, other.len};

    /* both slots valid, neither a table: both reasons, newest first */
    const char *img = image_with(p, n, 2);
    expect_load_error(img, "nor a slot image (slot B: ");
    expect_error(err, "; slot A: ");

    /* the newest slot's copy cannot be allocated: with no other valid slot, that is the error */
    img = image_with(p + 2, n + 2, 1);
    libc_fault_arm(LIBC_FAULT_ALLOC, 0, ENOMEM);
    expect_load_error(img, "nor a slot image (out of memory)");

    /* the scan's read fails (after table_source's own read of the magic) */
    libc_fault_arm(LIBC_FAULT_PREAD, 1, EIO);
    expect_load_error(img, "nor a slot image (device read failed (pread: Input/output error))");
    assert_false(libc_fault_pending(LIBC_FAULT_PREAD));

    /* the slot loaded, then closing the device fails (the first close is the magic probe's) */
    libc_fault_arm(LIBC_FAULT_CLOSE, 1, EIO);
    char want[600];
    (void)snprintf(want, sizeof want, "close %s: %s", img, strerror(EIO));
    expect_load_error(img, want);
    assert_false(libc_fault_pending(LIBC_FAULT_CLOSE));
    /* no slot loaded and the close fails too: the slot reason is the error told */
    libc_fault_arm(LIBC_FAULT_PREAD, 1, EIO);
    libc_fault_arm(LIBC_FAULT_CLOSE, 1, EIO);
    expect_load_error(img, "nor a slot image (device read failed (pread: Input/output error))");
    assert_false(libc_fault_pending(LIBC_FAULT_CLOSE));

    /* shorter than the magic: probed as a slot image, which it is too small to be */
    const char *const two = scratch_path("two.bin");
    write_file(two, other.bytes, 2);
    expect_load_error(two, "nor a slot image (image file is 2 bytes");

    /* too small to be an image: the device's reason, without the path a second time */
    const char *const tiny = scratch_path("tiny.img");
    write_file(tiny, junk, 100);
    char tiny_want[600];
    (void)snprintf(tiny_want, sizeof tiny_want,
                   "%s: not a gain table (no \"LQRK\" magic) nor a slot image (image file is 100 bytes",
                   tiny);
    expect_load_error(tiny, tiny_want);

    /* a character device is a slot device, never a table file: its own error, unwrapped */
    expect_load_error("/dev/null", "MEMGETINFO: ");
    assert_null(strstr(err, "not a gain table"));
}

static void test_kind_names(void **state)
{
    (void)state;
    assert_string_equal(table_source_kind_name(TABLE_SOURCE_KIND_BUILTIN), "builtin");
    assert_string_equal(table_source_kind_name(TABLE_SOURCE_KIND_FILE), "file");
    assert_string_equal(table_source_kind_name(TABLE_SOURCE_KIND_SLOT), "slot");
    assert_string_equal(table_source_kind_name((table_source_kind_t)7), "unknown");
}

int main(int argc, char **argv)
{
    if (argc != 4) {
        fprintf(stderr, "usage: %s BUILTIN.bin OTHER.bin SCRATCH_DIR\n", argv[0]);
        return 1;
    }
    if (!read_table_file(&builtin_expected, argv[1]) || !read_table_file(&other, argv[2])) {
        return 1;
    }
    scratch = argv[3];
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_builtin_is_the_expected_table_in_place),
        cmocka_unit_test(test_plain_table_file),
        cmocka_unit_test(test_slot_image_newest_valid_slot_then_fallback),
        cmocka_unit_test(test_newest_slot_not_a_table_falls_back_to_the_older),
        cmocka_unit_test(test_invalid_table_files_are_refused_with_the_reason),
        cmocka_unit_test(test_image_file_geometry),
        cmocka_unit_test(test_open_refuses_what_is_not_an_image_or_mtd),
        cmocka_unit_test(test_a_failed_create_leaves_no_image),
        cmocka_unit_test(test_device_io_errors_name_the_call),
        cmocka_unit_test(test_table_file_read_errors),
        cmocka_unit_test(test_slot_image_errors),
        cmocka_unit_test(test_kind_names),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
