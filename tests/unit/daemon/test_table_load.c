/*
 * test_table_load.c — the gain table latctld steers with (platform/linux/daemon/table_load.h):
 * from a file, the built-in copy and A/B flash slots (an image written through flash_slots, the
 * way latctl-flash writes one), each an exact copy of the table's bytes in a read-only mapping
 * (its permissions read from /proc/self/maps), named by where it came from; a missing table and
 * one solved for another vehicle refused with one line naming the table and why, leaving the
 * image empty.
 */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include <cmocka.h>

#include "flash_posix_dev.h"
#include "flash_slots.h"
#include "table_load.h"
#include "vehicle_file_load.h"

static const char TABLE[] = "tables/sedan.bin";

static vehicle_file_t vf;
static uint8_t table_bytes[65536];
static size_t table_len;

static int group_setup(void **state)
{
    (void)state;
    char err[256];
    if (!vehicle_file_load("tables/sedan.toml", &vf, err, sizeof err)) {
        fprintf(stderr, "%s\n", err);
        return -1;
    }
    FILE *f = fopen(TABLE, "rb");
    if (f == NULL) {
        return -1;
    }
    table_len = fread(table_bytes, 1, sizeof table_bytes, f);
    fclose(f);
    return table_len > 0 && table_len < sizeof table_bytes ? 0 : -1;
}

/** The permissions column of the /proc/self/maps line whose range holds `addr` (containing, not
 *  starting at: the kernel may merge neighbouring mappings of equal permissions, and under
 *  valgrind its own layout decides where a mapping's line starts). */
static const char *mapping_perms(const void *addr)
{
    static char perms[8];
    const unsigned long at = (unsigned long)(uintptr_t)addr;
    char line[512];
    FILE *maps = fopen("/proc/self/maps", "r");
    assert_non_null(maps);
    perms[0] = '\0';
    while (fgets(line, sizeof line, maps) != NULL) {
        unsigned long lo = 0, hi = 0;
        char p[8] = "";
        if (sscanf(line, "%lx-%lx %7s", &lo, &hi, p) == 3 && lo <= at && at < hi) {
            memcpy(perms, p, sizeof perms);
            break;
        }
    }
    fclose(maps);
    return perms;
}

static void expect_read_only_copy(const daemon_table_image_t *img)
{
    assert_non_null(img->map);
    const long page = sysconf(_SC_PAGESIZE);
    assert_true(img->map_bytes >= table_len && img->map_bytes % (size_t)page == 0);
    assert_true(img->map_bytes < table_len + (size_t)page);
    assert_memory_equal(img->map, table_bytes, table_len);
    assert_ptr_equal(img->table.bytes, img->map); /* the view reads the copy */
    assert_true(img->table.n_rows > 0);
    assert_string_equal(mapping_perms(img->map), "r--p");
}

static void test_a_table_file_becomes_a_read_only_copy(void **state)
{
    (void)state;
    daemon_table_image_t img;
    char err[512] = "";
    assert_int_equal(table_load(TABLE, &vf, &img, err, sizeof err), TABLE_LOAD_OK);
    assert_string_equal(err, "");
    assert_int_equal(img.kind, TABLE_SOURCE_KIND_FILE);
    assert_string_equal(img.origin, "file");
    expect_read_only_copy(&img);
    table_image_release(&img);
    assert_null(img.map);
    assert_int_equal(img.map_bytes, 0);
    table_image_release(&img); /* idempotent */
}

static void test_the_builtin_table_is_copied_too(void **state)
{
    (void)state;
    daemon_table_image_t img;
    char err[512];
    assert_int_equal(table_load("builtin", &vf, &img, err, sizeof err), TABLE_LOAD_OK);
    assert_int_equal(img.kind, TABLE_SOURCE_KIND_BUILTIN);
    assert_string_equal(img.origin, "builtin");
    expect_read_only_copy(&img); /* the build links tables/sedan.bin */
    table_image_release(&img);
}

static void test_flash_slots_name_the_slot_and_a_fallback(void **state)
{
    (void)state;
    char path[64], err[512];
    snprintf(path, sizeof path, "/tmp/latctl_table_load_test_%ld.img", (long)getpid());
    (void)unlink(path);
    flash_posix_t dev;
    assert_true(flash_posix_open(&dev, path, true, 64u * 1024u, err, sizeof err));
    /* two writes: A gets sequence 1, B sequence 2 */
    assert_int_equal(flash_slots_write(&dev.dev, table_bytes, (uint32_t)table_len, NULL), FLASH_OK);
    assert_int_equal(flash_slots_write(&dev.dev, table_bytes, (uint32_t)table_len, NULL), FLASH_OK);
    assert_true(flash_posix_close(&dev));
    daemon_table_image_t img;
    assert_int_equal(table_load(path, &vf, &img, err, sizeof err), TABLE_LOAD_OK);
    assert_int_equal(img.kind, TABLE_SOURCE_KIND_SLOT);
    assert_string_equal(img.origin, "slot B, sequence 2");
    expect_read_only_copy(&img);
    table_image_release(&img);
    /* B's payload is valid flash data but no whole table (its first 4 KiB): A is used */
    static uint8_t not_a_table[4096];
    memcpy(not_a_table, table_bytes, sizeof not_a_table);
    assert_true(flash_posix_open(&dev, path, true, 0, err, sizeof err));
    assert_int_equal(flash_slots_write(&dev.dev, table_bytes, (uint32_t)table_len, NULL), FLASH_OK);
    assert_int_equal(flash_slots_write(&dev.dev, not_a_table, sizeof not_a_table, NULL), FLASH_OK);
    assert_true(flash_posix_close(&dev));
    assert_int_equal(table_load(path, &vf, &img, err, sizeof err), TABLE_LOAD_OK);
    assert_string_equal(img.origin, "slot A, sequence 3, newer slot invalid");
    expect_read_only_copy(&img);
    table_image_release(&img);
    (void)unlink(path);
}

static void test_a_missing_table_is_named_and_nothing_is_held(void **state)
{
    (void)state;
    daemon_table_image_t img;
    memset(&img, 0x5a, sizeof img);
    char err[512];
    assert_int_equal(table_load("/nonexistent/t.bin", &vf, &img, err, sizeof err),
                     TABLE_LOAD_BAD_SOURCE);
    assert_memory_equal(err, "table: /nonexistent/t.bin", strlen("table: /nonexistent/t.bin"));
    assert_non_null(strstr(err, "No such file or directory"));
    assert_null(img.map);
    assert_int_equal(img.map_bytes, 0);
}

static void test_a_table_for_another_vehicle_is_refused(void **state)
{
    (void)state;
    vehicle_file_t other = vf;
    other.ts_s = 2.0f * vf.ts_s;
    daemon_table_image_t img;
    char err[512];
    assert_int_equal(table_load(TABLE, &other, &img, err, sizeof err), TABLE_LOAD_MISMATCH);
    char want[256];
    snprintf(want, sizeof want, "table: %s was solved for another vehicle or Q/R: ts: table ",
             TABLE);
    assert_memory_equal(err, want, strlen(want));
    assert_null(img.map); /* the copy is unmapped again */
    assert_int_equal(img.map_bytes, 0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_a_table_file_becomes_a_read_only_copy),
        cmocka_unit_test(test_the_builtin_table_is_copied_too),
        cmocka_unit_test(test_flash_slots_name_the_slot_and_a_fallback),
        cmocka_unit_test(test_a_missing_table_is_named_and_nothing_is_held),
        cmocka_unit_test(test_a_table_for_another_vehicle_is_refused),
    };
    return cmocka_run_group_tests(tests, group_setup, NULL);
}
