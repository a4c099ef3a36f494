/*
 * latctl-flash — write, verify and inspect gain tables in A/B flash slots.
 *
 * DEVICE is an MTD character device (/dev/mtdN) or an image file (see firmware/flash/README.md).
 * TABLE is a table file, "builtin" (the table linked into this program) or another slot image.
 * Exit status: 0 ok, 1 usage, 2 table refused (invalid, too large, wrong vehicle),
 * 3 device error or no valid slot, 4 verify found different bytes.
 */
#include <errno.h>
#include <getopt.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "flash_posix_dev.h"
#include "flash_slots.h"
#include "table_source.h"
#include "vehicle_file.h"
#include "vehicle_file_load.h"

enum {
    EXIT_USAGE = 1,
    EXIT_REFUSED = 2,
    EXIT_DEVICE = 3,
    EXIT_MISMATCH = 4,
    ERR_LEN = 256,
};

static const char SLOT_NAMES[FLASH_SLOT_COUNT] = {'A', 'B'};

typedef struct {
    const char *vehicle_path; /* --vehicle */
    uint32_t image_bytes;     /* --image-kib: create a missing image file of this size */
    bool pause;               /* --pause-at given */
    uint32_t pause_at;        /* --pause-at: stop once this many bytes are programmed */
} options_t;

static void usage(void)
{
    fputs("usage: latctl-flash write DEVICE TABLE [--vehicle V.toml] [--image-kib N]\n"
          "                            [--pause-at BYTES]\n"
          "       latctl-flash verify DEVICE [TABLE] [--vehicle V.toml]\n"
          "       latctl-flash info DEVICE\n"
          "\n"
          "DEVICE: an MTD character device (/dev/mtdN) or a flash image file; TABLE: a table\n"
          "file, 'builtin', or a slot image. write programs the inactive slot and commits it\n"
          "only once read back; verify checks the slot the daemon would use (and that it holds\n"
          "TABLE); info lists both slots.\n"
          "  --vehicle V.toml  refuse (write) / fail (verify) unless the table was solved for V\n"
          "  --image-kib N     create DEVICE as an erased N KiB image file if it does not exist\n"
          "  --pause-at BYTES  for power-loss tests: once BYTES bytes are programmed (0: right\n"
          "                    after the erase) print 'paused: programmed=BYTES' on stderr and\n"
          "                    wait until stdin closes (a test kills the writer there)\n"
          "\n"
          "examples:\n"
          "  latctl-flash write /dev/mtd0 tables/sedan.bin --vehicle tables/sedan.toml\n"
          "  latctl-flash verify /dev/mtd0 tables/sedan.bin\n"
          "  latctl-flash write build/flash.img builtin --image-kib 128\n"
          "  latctl-flash info build/flash.img\n",
          stderr);
}

/* ---- pausing: a flash_dev_t wrapper that stops mid-write for power-loss tests ---- */

typedef struct {
    const flash_dev_t *inner;
    uint32_t pause_at;   /* programmed-byte count to stop at (0: right after the erase) */
    uint32_t programmed; /* bytes programmed so far */
    bool paused;
} pausing_t;

/* Say where we are and block until stdin closes: the test SIGKILLs us here, exactly between
 * two programmed bytes, or closes stdin to let the write go on. */
static void pause_here(pausing_t *p)
{
    p->paused = true;
    fprintf(stderr, "paused: programmed=%u\n", p->programmed);
    fflush(stderr);
    while (getchar() != EOF) {
    }
}

static bool pausing_read(void *ctx, uint32_t offset, void *buf, uint32_t len)
{
    const pausing_t *const p = ctx;
    return p->inner->read(p->inner->ctx, offset, buf, len);
}

static bool pausing_erase(void *ctx, uint32_t offset, uint32_t len)
{
    pausing_t *const p = ctx;
    const bool ok = p->inner->erase(p->inner->ctx, offset, len);
    if (ok && !p->paused && p->pause_at == 0u) {
        pause_here(p);
    }
    return ok;
}

static bool pausing_write(void *ctx, uint32_t offset, const void *buf, uint32_t len)
{
    pausing_t *const p = ctx;
    const uint8_t *const src = buf;
    uint32_t done = 0;
    if (!p->paused && p->pause_at > p->programmed && p->pause_at - p->programmed < len) {
        done = p->pause_at - p->programmed;
        if (!p->inner->write(p->inner->ctx, offset, src, done)) {
            return false;
        }
        p->programmed += done;
        pause_here(p);
    }
    if (!p->inner->write(p->inner->ctx, offset + done, src + done, len - done)) {
        return false;
    }
    p->programmed += len - done;
    if (!p->paused && p->programmed == p->pause_at) {
        pause_here(p);
    }
    return true;
}

/* ---- commands ---- */

/* `verdict` starts the message: "refusing" (write) or "verify failed" (verify). */
static int check_vehicle(const options_t *o, const table_source_t *t, const char *what,
                         const char *verdict)
{
    if (o->vehicle_path == NULL) {
        return 0;
    }
    vehicle_file_t vf;
    char err[ERR_LEN];
    if (!vehicle_file_load(o->vehicle_path, &vf, err, sizeof err)) {
        fprintf(stderr, "latctl-flash: %s\n", err);
        return EXIT_USAGE;
    }
    if (!vehicle_file_matches_table(&vf, &t->table, err, sizeof err)) {
        fprintf(stderr, "latctl-flash: %s: %s was not solved for %s: %s\n", verdict, what,
                o->vehicle_path, err);
        return EXIT_REFUSED;
    }
    return 0;
}

static int device_error(const char *path, const flash_posix_t *dev, flash_status_t st)
{
    char io[ERR_LEN];
    flash_posix_describe_error(dev, io, sizeof io);
    fprintf(stderr, "latctl-flash: %s: %s (%s)\n", path, flash_status_name(st), io);
    return EXIT_DEVICE;
}

static int write_table(flash_posix_t *dev, const char *path, const table_source_t *t,
                       const options_t *o)
{
    const uint32_t capacity = flash_slots_capacity(&dev->dev);
    if (capacity == 0u) {
        fprintf(stderr, "latctl-flash: %s: %u bytes with %u-byte erase blocks cannot hold two "
                "slots\n", path, dev->dev.size_bytes, dev->dev.erase_bytes);
        return EXIT_DEVICE;
    }
    if (t->len > capacity) {
        fprintf(stderr, "latctl-flash: refusing: the table is %zu bytes, a slot on %s holds at "
                "most %u\n", t->len, path, capacity);
        return EXIT_REFUSED;
    }
    /* the pause point is rounded down to whole program units, so a split write stays legal */
    pausing_t pausing = {.inner = &dev->dev,
                         .pause_at = o->pause_at - o->pause_at % dev->dev.write_bytes};
    const flash_dev_t pausing_dev = {
        .ctx = &pausing, .size_bytes = dev->dev.size_bytes, .erase_bytes = dev->dev.erase_bytes,
        .write_bytes = dev->dev.write_bytes, .read = pausing_read, .erase = pausing_erase,
        .write = pausing_write,
    };
    const flash_dev_t *const use = o->pause ? &pausing_dev : &dev->dev;
    flash_slots_t after;
    struct timespec t0, t1;
    const bool timed = clock_gettime(CLOCK_MONOTONIC, &t0) == 0;
    const flash_status_t st = flash_slots_write(use, t->bytes, (uint32_t)t->len, &after);
    if (st != FLASH_OK) {
        return device_error(path, dev, st);
    }
    printf("wrote %zu bytes to slot %c of %s, sequence %u, verified", t->len,
           SLOT_NAMES[after.active], path, after.slot[after.active].sequence);
    if (timed && clock_gettime(CLOCK_MONOTONIC, &t1) == 0) {
        const double ms = (double)(t1.tv_sec - t0.tv_sec) * 1e3 +
                          (double)(t1.tv_nsec - t0.tv_nsec) * 1e-6;
        printf(" (erase, program, read back: %.1f ms)", ms);
    }
    printf("\n");
    return 0;
}

static int cmd_write(const char *path, const char *table_spec, const options_t *o)
{
    table_source_t t;
    char err[ERR_LEN];
    if (!table_source_load(table_spec, &t, err, sizeof err)) {
        fprintf(stderr, "latctl-flash: refusing: the table fails validation: %s\n", err);
        return EXIT_REFUSED;
    }
    int rc = check_vehicle(o, &t, table_spec, "refusing");
    if (rc == 0) {
        flash_posix_t dev;
        if (!flash_posix_open(&dev, path, true, o->image_bytes, err, sizeof err)) {
            fprintf(stderr, "latctl-flash: %s\n", err);
            rc = EXIT_DEVICE;
        } else {
            rc = write_table(&dev, path, &t, o);
            if (!flash_posix_close(&dev) && rc == 0) {
                fprintf(stderr, "latctl-flash: close %s: %s\n", path, strerror(errno));
                rc = EXIT_DEVICE;
            }
        }
    }
    table_source_release(&t);
    return rc;
}

static void print_table_summary(const table_source_t *t)
{
    const lat_table_t *const tb = &t->table;
    const uint8_t *const crc = t->bytes + t->len - 4u; /* the table's own trailing CRC-32 */
    printf("table: %zu bytes, %u rows in %u segments, %.6g..%.6g m/s, %s, ts %.6g s, crc 0x%08x\n",
           t->len, tb->n_rows, tb->n_segments, (double)tb->v_min_m_s, (double)tb->v_max_m_s,
           lat_table_method_name(tb->params.method), (double)tb->params.ts_s,
           (uint32_t)crc[0] | (uint32_t)crc[1] << 8 | (uint32_t)crc[2] << 16 |
               (uint32_t)crc[3] << 24);
}

static int cmd_info(const char *path)
{
    flash_posix_t dev;
    char err[ERR_LEN];
    if (!flash_posix_open(&dev, path, false, 0, err, sizeof err)) {
        fprintf(stderr, "latctl-flash: %s\n", err);
        return EXIT_DEVICE;
    }
    flash_slots_t scan;
    const flash_status_t st = flash_slots_scan(&dev.dev, &scan);
    printf("device: %s, %s, %u bytes, erase %u, write %u\n", path, dev.is_mtd ? "mtd" : "image",
           dev.dev.size_bytes, dev.dev.erase_bytes, dev.dev.write_bytes);
    int rc = 0;
    if (st == FLASH_ERR_GEOMETRY || st == FLASH_ERR_READ) {
        rc = device_error(path, &dev, st);
    } else {
        printf("slot bytes: %u (capacity %u)\n", scan.slot_bytes, flash_slots_capacity(&dev.dev));
        for (uint32_t i = 0; i < FLASH_SLOT_COUNT; i++) {
            const flash_slot_info_t *const s = &scan.slot[i];
            printf("slot %c: offset 0x%x, %s", SLOT_NAMES[i], s->offset_bytes,
                   flash_slot_state_name(s->state));
            if (s->state == FLASH_SLOT_VALID || s->state == FLASH_SLOT_BAD_PAYLOAD) {
                printf(", sequence %u, payload %u bytes, payload crc 0x%08x", s->sequence,
                       s->payload_bytes, s->payload_crc);
            }
            printf("\n");
        }
    }
    (void)flash_posix_close(&dev);
    if (rc != 0) {
        return rc;
    }
    table_source_t t;
    if (!table_source_load(path, &t, err, sizeof err)) {
        printf("active: none\n");
        fprintf(stderr, "latctl-flash: %s\n", err);
        return EXIT_DEVICE;
    }
    printf("active: %c, sequence %u%s\n", SLOT_NAMES[t.slot_index], t.slot_sequence,
           t.slot_fallback ? " (the newer valid slot is not a valid table)" : "");
    print_table_summary(&t);
    table_source_release(&t);
    return 0;
}

static int cmd_verify(const char *path, const char *table_spec, const options_t *o)
{
    table_source_t on_device;
    char err[ERR_LEN];
    if (!table_source_load(path, &on_device, err, sizeof err)) {
        fprintf(stderr, "latctl-flash: verify failed: %s\n", err);
        return EXIT_DEVICE;
    }
    int rc = check_vehicle(o, &on_device, path, "verify failed");
    if (rc == 0 && table_spec != NULL) {
        table_source_t expected;
        if (!table_source_load(table_spec, &expected, err, sizeof err)) {
            fprintf(stderr, "latctl-flash: %s\n", err);
            rc = EXIT_REFUSED;
        } else {
            if (expected.len != on_device.len ||
                memcmp(expected.bytes, on_device.bytes, expected.len) != 0) {
                fprintf(stderr, "latctl-flash: verify failed: %s slot %c differs from %s\n", path,
                        SLOT_NAMES[on_device.slot_index], table_spec);
                rc = EXIT_MISMATCH;
            }
            table_source_release(&expected);
        }
    }
    if (rc == 0) {
        printf("verified: %s slot %c, sequence %u, %zu bytes%s%s\n", path,
               SLOT_NAMES[on_device.slot_index], on_device.slot_sequence, on_device.len,
               table_spec != NULL ? ", identical to " : "", table_spec != NULL ? table_spec : "");
    }
    table_source_release(&on_device);
    return rc;
}

static bool parse_u32(const char *s, uint32_t min, uint32_t max, uint32_t *out)
{
    char *end;
    errno = 0;
    const unsigned long v = strtoul(s, &end, 10);
    if (errno != 0 || end == s || *end != '\0' || v < min || v > max) {
        return false;
    }
    *out = (uint32_t)v;
    return true;
}

int main(int argc, char **argv)
{
    options_t o = {0};
    static const struct option longopts[] = {
        {"vehicle", required_argument, NULL, 'v'},
        {"image-kib", required_argument, NULL, 'k'},
        {"pause-at", required_argument, NULL, 'p'},
        {"help", no_argument, NULL, 'h'},
        {NULL, 0, NULL, 0},
    };
    int c;
    uint32_t v;
    while ((c = getopt_long(argc, argv, "h", longopts, NULL)) != -1) {
        switch (c) {
        case 'v': o.vehicle_path = optarg; break;
        case 'k':
            if (!parse_u32(optarg, 2, 4u * 1024u * 1024u, &v)) {
                fprintf(stderr, "latctl-flash: --image-kib wants 2..4194304, got '%s'\n", optarg);
                return EXIT_USAGE;
            }
            o.image_bytes = v * 1024u;
            break;
        case 'p':
            if (!parse_u32(optarg, 0, UINT32_MAX, &o.pause_at)) {
                fprintf(stderr, "latctl-flash: --pause-at wants a byte count, got '%s'\n", optarg);
                return EXIT_USAGE;
            }
            o.pause = true;
            break;
        case 'h': usage(); return 0;
        default: usage(); return EXIT_USAGE;
        }
    }
    const int n = argc - optind;
    char **const a = argv + optind;
    if (n == 3 && strcmp(a[0], "write") == 0) {
        return cmd_write(a[1], a[2], &o);
    }
    if ((n == 2 || n == 3) && strcmp(a[0], "verify") == 0) {
        return cmd_verify(a[1], n == 3 ? a[2] : NULL, &o);
    }
    if (n == 2 && strcmp(a[0], "info") == 0 && o.vehicle_path == NULL) {
        return cmd_info(a[1]);
    }
    usage();
    return EXIT_USAGE;
}
