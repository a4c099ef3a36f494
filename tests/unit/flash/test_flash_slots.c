/*
 * test_flash_slots.c — A/B slot logic on a simulated NOR flash (nor_sim.h).
 *
 * The oracle for the on-flash layout is firmware/flash/README.md, decoded here by hand with a
 * bitwise CRC-32 of our own; power loss is a byte budget that runs out at chosen offsets (edges
 * plus random ones; the seed is printed and LATCTL_TEST_SEED replays it).
 */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include <cmocka.h>

#include "flash_slots.h"
#include "nor_sim.h"

enum {
    DEV_BYTES = 16 * 1024,
    ERASE_BYTES = 1024,
    SLOT_BYTES = 8 * 1024,
    HDR = 32,
    PAYLOAD_BYTES = 3000, /* spans three erase blocks with the header */
    N_RANDOM_CUTS = 40,
};

static uint8_t mem[DEV_BYTES];
static nor_sim_t sim;
static uint8_t table1[PAYLOAD_BYTES], table2[PAYLOAD_BYTES], table3[PAYLOAD_BYTES];
static uint32_t rng_state;

static uint32_t rng_next(void)
{
    rng_state ^= rng_state << 13;
    rng_state ^= rng_state >> 17;
    rng_state ^= rng_state << 5;
    return rng_state;
}

static void fill_random(uint8_t *p, size_t n)
{
    for (size_t i = 0; i < n; i++) {
        p[i] = (uint8_t)rng_next();
    }
}

/* Bitwise reflected CRC-32 (zlib's), independent of the nibble table under test. */
static uint32_t crc32_bitwise(const uint8_t *p, size_t n)
{
    uint32_t c = 0xFFFFFFFFu;
    for (size_t i = 0; i < n; i++) {
        c ^= p[i];
        for (int k = 0; k < 8; k++) {
            c = (c & 1u) ? (c >> 1) ^ 0xEDB88320u : c >> 1;
        }
    }
    return ~c;
}

static uint32_t le32(const uint8_t *p)
{
    return (uint32_t)p[0] | (uint32_t)p[1] << 8 | (uint32_t)p[2] << 16 | (uint32_t)p[3] << 24;
}

static void put_le32(uint8_t *p, uint32_t v)
{
    for (int i = 0; i < 4; i++) {
        p[i] = (uint8_t)(v >> (8 * i));
    }
}

static int setup_erased(void **state)
{
    (void)state;
    memset(mem, 0xFF, sizeof mem);
    nor_sim_init(&sim, mem, DEV_BYTES, ERASE_BYTES, 1);
    return 0;
}

/* Scan with full power and check that `payload` is active with `sequence` in slot `index`. */
static void assert_active(uint32_t index, uint32_t sequence, const uint8_t *payload, uint32_t n)
{
    nor_sim_t fresh;
    nor_sim_init(&fresh, mem, DEV_BYTES, ERASE_BYTES, 1);
    flash_slots_t scan;
    assert_int_equal(flash_slots_scan(&fresh.dev, &scan), FLASH_OK);
    assert_int_equal(scan.active, index);
    assert_int_equal(scan.slot[index].sequence, sequence);
    assert_int_equal(scan.slot[index].payload_bytes, n);
    static uint8_t got[SLOT_BYTES];
    assert_int_equal(flash_slots_read_payload(&fresh.dev, &scan, index, got, sizeof got), FLASH_OK);
    assert_memory_equal(got, payload, n);
}

static void write_ok(const uint8_t *payload, uint32_t n, uint32_t expect_index)
{
    flash_slots_t after;
    memset(&after, 0xA5, sizeof after); /* what the write reports must all be written by it */
    assert_int_equal(flash_slots_write(&sim.dev, payload, n, &after), FLASH_OK);
    assert_int_equal(after.active, expect_index);
    assert_int_equal(after.slot[expect_index].payload_bytes, n);
}

static void test_geometry(void **state)
{
    (void)state;
    assert_int_equal(flash_slots_slot_bytes(&sim.dev), SLOT_BYTES);
    assert_int_equal(flash_slots_capacity(&sim.dev), SLOT_BYTES - HDR);
    nor_sim_t odd;
    nor_sim_init(&odd, mem, 5 * ERASE_BYTES + 100, ERASE_BYTES, 1); /* 2 blocks per slot */
    assert_int_equal(flash_slots_slot_bytes(&odd.dev), 2 * ERASE_BYTES);
    nor_sim_init(&odd, mem, ERASE_BYTES, ERASE_BYTES, 1); /* one block: no room for two */
    assert_int_equal(flash_slots_slot_bytes(&odd.dev), 0);
    flash_slots_t scan;
    assert_int_equal(flash_slots_scan(&odd.dev, &scan), FLASH_ERR_GEOMETRY);
    assert_int_equal(flash_slots_write(&odd.dev, table1, 10, NULL), FLASH_ERR_GEOMETRY);
    nor_sim_init(&odd, mem, DEV_BYTES, ERASE_BYTES, 64); /* program unit larger than a header */
    assert_int_equal(flash_slots_slot_bytes(&odd.dev), 0);
    nor_sim_init(&odd, mem, DEV_BYTES, ERASE_BYTES, 3); /* not a power of two */
    assert_int_equal(flash_slots_slot_bytes(&odd.dev), 0);
}

static void test_empty_device_has_no_valid_slot(void **state)
{
    (void)state;
    flash_slots_t scan;
    assert_int_equal(flash_slots_scan(&sim.dev, &scan), FLASH_ERR_NO_VALID_SLOT);
    assert_int_equal(scan.active, FLASH_SLOT_COUNT);
    assert_int_equal(scan.slot[0].state, FLASH_SLOT_ERASED);
    assert_int_equal(scan.slot[1].state, FLASH_SLOT_ERASED);
    uint8_t buf[16];
    assert_int_equal(flash_slots_read_payload(&sim.dev, &scan, 0, buf, sizeof buf),
                     FLASH_ERR_NO_VALID_SLOT);
}

static void test_header_matches_documented_layout(void **state)
{
    (void)state;
    write_ok(table1, PAYLOAD_BYTES, 0);
    const uint8_t *const h = mem;
    assert_memory_equal(h, "LTSL", 4);
    assert_int_equal(h[4] | h[5] << 8, 1);
    assert_int_equal(h[6] | h[7] << 8, HDR);
    assert_int_equal(le32(h + 8), 1);
    assert_int_equal(le32(h + 12), PAYLOAD_BYTES);
    assert_int_equal(le32(h + 16), crc32_bitwise(table1, PAYLOAD_BYTES));
    assert_int_equal(le32(h + 20), SLOT_BYTES);
    assert_int_equal(le32(h + 24), 0);
    assert_int_equal(le32(h + 28), crc32_bitwise(h, 28));
    assert_memory_equal(mem + HDR, table1, PAYLOAD_BYTES);
    for (uint32_t i = HDR + PAYLOAD_BYTES; i < DEV_BYTES; i++) {
        assert_int_equal(mem[i], 0xFF); /* slot B and the rest of slot A untouched */
    }
}

static void test_writes_alternate_and_never_touch_the_active_slot(void **state)
{
    (void)state;
    static uint8_t before[SLOT_BYTES];
    write_ok(table1, PAYLOAD_BYTES, 0);
    assert_active(0, 1, table1, PAYLOAD_BYTES);
    memcpy(before, mem, SLOT_BYTES);
    write_ok(table2, PAYLOAD_BYTES - 7, 1);
    assert_memory_equal(mem, before, SLOT_BYTES);
    assert_active(1, 2, table2, PAYLOAD_BYTES - 7);
    memcpy(before, mem + SLOT_BYTES, SLOT_BYTES);
    write_ok(table3, 100, 0);
    assert_memory_equal(mem + SLOT_BYTES, before, SLOT_BYTES);
    assert_active(0, 3, table3, 100);
    write_ok(table1, PAYLOAD_BYTES, 1);
    assert_active(1, 4, table1, PAYLOAD_BYTES);
}

static void test_refuses_empty_and_oversized_payloads_without_touching_flash(void **state)
{
    (void)state;
    static uint8_t big[SLOT_BYTES], before[DEV_BYTES];
    fill_random(big, sizeof big);
    write_ok(table1, PAYLOAD_BYTES, 0);
    memcpy(before, mem, sizeof mem);
    assert_int_equal(flash_slots_write(&sim.dev, big, SLOT_BYTES - HDR + 1, NULL),
                     FLASH_ERR_TOO_LARGE);
    assert_int_equal(flash_slots_write(&sim.dev, big, 0, NULL), FLASH_ERR_TOO_LARGE);
    assert_memory_equal(mem, before, sizeof mem);
    write_ok(big, SLOT_BYTES - HDR, 1); /* exactly a slot fills it */
    assert_active(1, 2, big, SLOT_BYTES - HDR);
}

/* Bytes a complete write of table3[0..n) erases plus programs from the current content, and the
 * image it leaves in `final` (measured on a copy with a budget counting down). */
static long full_write_cost(uint32_t n, uint8_t *final)
{
    memcpy(final, mem, sizeof mem);
    nor_sim_t counter;
    nor_sim_init(&counter, final, DEV_BYTES, ERASE_BYTES, 1);
    const long start = 1L << 30;
    counter.budget = start;
    assert_int_equal(flash_slots_write(&counter.dev, table3, n, NULL), FLASH_OK);
    return start - counter.budget;
}

/* From the current content, cut the power after each budget in a list (edges + random) while
 * writing table3, and check the previous payload stays active unless the medium already holds
 * the complete new image (a cut on a byte that needed no programming); after each cut a write
 * with the power back must work. */
static void check_power_cuts(uint32_t prev_index, uint32_t prev_seq, const uint8_t *prev,
                             uint32_t prev_n)
{
    static uint8_t start[DEV_BYTES], final[DEV_BYTES];
    memcpy(start, mem, sizeof mem);
    const long total = full_write_cost(PAYLOAD_BYTES, final);
    const long erase_total = 3 * ERASE_BYTES;
    assert_int_equal(total, erase_total + PAYLOAD_BYTES + HDR);
    long cuts[16 + N_RANDOM_CUTS];
    size_t n_cuts = 0;
    const long edges[] = {0, 1, ERASE_BYTES, erase_total - 1, erase_total, erase_total + 1,
                          total - HDR - 1, total - HDR, total - HDR + 1, total - 4, total - 1};
    for (size_t i = 0; i < sizeof edges / sizeof edges[0]; i++) {
        cuts[n_cuts++] = edges[i];
    }
    for (int i = 0; i < N_RANDOM_CUTS; i++) {
        cuts[n_cuts++] = (long)(rng_next() % (uint32_t)total);
    }
    size_t kept = 0;
    for (size_t i = 0; i < n_cuts; i++) {
        memcpy(mem, start, sizeof mem);
        nor_sim_init(&sim, mem, DEV_BYTES, ERASE_BYTES, 1);
        sim.budget = cuts[i];
        assert_int_not_equal(flash_slots_write(&sim.dev, table3, PAYLOAD_BYTES, NULL), FLASH_OK);
        assert_true(sim.dead);
        if (memcmp(mem, final, sizeof mem) == 0) {
            assert_true(cuts[i] >= total - 4); /* only in the header CRC, where bytes may be FF */
            assert_active(1u - prev_index, prev_seq + 1u, table3, PAYLOAD_BYTES);
        } else {
            assert_active(prev_index, prev_seq, prev, prev_n);
            kept++;
        }
        /* power back: the interrupted write can be redone and then wins */
        nor_sim_init(&sim, mem, DEV_BYTES, ERASE_BYTES, 1);
        write_ok(table3, PAYLOAD_BYTES, 1u - prev_index);
        assert_active(1u - prev_index, prev_seq + 1u, table3, PAYLOAD_BYTES);
    }
    assert_true(kept >= 20u);
    printf("      %zu power cuts in %ld bytes erased + programmed: previous table kept %zu times\n",
           n_cuts, total, kept);
    /* and with exactly the full budget the write completes */
    memcpy(mem, start, sizeof mem);
    nor_sim_init(&sim, mem, DEV_BYTES, ERASE_BYTES, 1);
    sim.budget = total;
    write_ok(table3, PAYLOAD_BYTES, 1u - prev_index);
    assert_active(1u - prev_index, prev_seq + 1u, table3, PAYLOAD_BYTES);
}

static void test_power_loss_with_one_valid_slot(void **state)
{
    (void)state;
    write_ok(table1, PAYLOAD_BYTES, 0);
    check_power_cuts(0, 1, table1, PAYLOAD_BYTES);
}

static void test_power_loss_overwriting_the_older_slot(void **state)
{
    (void)state;
    write_ok(table1, PAYLOAD_BYTES, 0);
    write_ok(table2, PAYLOAD_BYTES - 11, 1);
    check_power_cuts(1, 2, table2, PAYLOAD_BYTES - 11);
}

static void test_any_corrupt_byte_of_the_active_slot_falls_back(void **state)
{
    (void)state;
    write_ok(table1, PAYLOAD_BYTES, 0);
    write_ok(table2, PAYLOAD_BYTES, 1);
    size_t checked = 0;
    for (uint32_t pos = 0; pos < HDR + PAYLOAD_BYTES; pos += pos < HDR ? 1u : 37u) {
        mem[SLOT_BYTES + pos] ^= 0x10u;
        flash_slots_t scan;
        assert_int_equal(flash_slots_scan(&sim.dev, &scan), FLASH_OK);
        assert_int_not_equal(scan.slot[1].state, FLASH_SLOT_VALID);
        assert_int_equal(scan.slot[1].state, pos < HDR ? FLASH_SLOT_BAD_HEADER
                                                       : FLASH_SLOT_BAD_PAYLOAD);
        assert_active(0, 1, table1, PAYLOAD_BYTES);
        mem[SLOT_BYTES + pos] ^= 0x10u;
        checked++;
    }
    assert_true(checked > HDR + 50);
    assert_active(1, 2, table2, PAYLOAD_BYTES);
}

static void test_none_valid_is_an_error(void **state)
{
    (void)state;
    write_ok(table1, PAYLOAD_BYTES, 0);
    write_ok(table2, PAYLOAD_BYTES, 1);
    mem[HDR + 5] ^= 1u;
    mem[SLOT_BYTES + 3] ^= 1u;
    flash_slots_t scan;
    assert_int_equal(flash_slots_scan(&sim.dev, &scan), FLASH_ERR_NO_VALID_SLOT);
    assert_int_equal(scan.slot[0].state, FLASH_SLOT_BAD_PAYLOAD);
    assert_int_equal(scan.slot[1].state, FLASH_SLOT_BAD_HEADER);
    uint8_t buf[PAYLOAD_BYTES];
    assert_int_equal(flash_slots_read_payload(&sim.dev, &scan, 0, buf, sizeof buf),
                     FLASH_ERR_NO_VALID_SLOT);
    /* a new write still goes in and becomes the only valid slot */
    write_ok(table3, PAYLOAD_BYTES, 0);
    assert_active(0, 1, table3, PAYLOAD_BYTES);
}

/* Overwrite slot `index`'s sequence number and reseal its header (layout per the README). */
static void set_sequence(uint32_t index, uint32_t sequence)
{
    uint8_t *const h = mem + index * SLOT_BYTES;
    put_le32(h + 8, sequence);
    put_le32(h + 28, crc32_bitwise(h, 28));
}

static void test_sequence_number_wraps(void **state)
{
    (void)state;
    /* hand-edited headers on RAM: program-only rules do not apply to the test's own pokes */
    write_ok(table1, PAYLOAD_BYTES, 0);
    write_ok(table2, PAYLOAD_BYTES, 1);
    set_sequence(0, 0xFFFFFFFFu);
    set_sequence(1, 0u);
    assert_active(1, 0, table2, PAYLOAD_BYTES);
    set_sequence(0, 0xFFFFFFFEu);
    set_sequence(1, 0xFFFFFFFDu);
    assert_active(0, 0xFFFFFFFEu, table1, PAYLOAD_BYTES);
    write_ok(table3, 10, 1);
    assert_active(1, 0xFFFFFFFFu, table3, 10);
    write_ok(table1, 20, 0);
    assert_active(0, 0, table1, 20);
}

static void test_program_granularity_pads_the_tail(void **state)
{
    (void)state;
    nor_sim_init(&sim, mem, DEV_BYTES, ERASE_BYTES, 8);
    write_ok(table1, 13, 0); /* 13 bytes: one whole unit plus a 5-byte tail padded to 8 */
    flash_slots_t scan;
    assert_int_equal(flash_slots_scan(&sim.dev, &scan), FLASH_OK);
    assert_int_equal(scan.slot[0].payload_bytes, 13);
    assert_memory_equal(mem + HDR, table1, 13);
    assert_int_equal(mem[HDR + 13], 0xFF);
    assert_int_equal(mem[HDR + 15], 0xFF);
}

static void test_failed_readback_keeps_the_previous_table(void **state)
{
    (void)state;
    write_ok(table1, PAYLOAD_BYTES, 0);
    sim.stuck_offset = SLOT_BYTES + HDR + 1234; /* a bit that will not program in slot B */
    table2[1234] = 0x00; /* make sure that byte needs programming */
    assert_int_equal(flash_slots_write(&sim.dev, table2, PAYLOAD_BYTES, NULL), FLASH_ERR_VERIFY);
    assert_int_equal(mem[SLOT_BYTES] & mem[SLOT_BYTES + 1], 0xFF); /* no header committed */
    assert_active(0, 1, table1, PAYLOAD_BYTES);
}

static void test_read_errors_are_reported(void **state)
{
    (void)state;
    write_ok(table1, PAYLOAD_BYTES, 0);
    sim.fail_reads = true;
    flash_slots_t scan;
    assert_int_equal(flash_slots_scan(&sim.dev, &scan), FLASH_ERR_READ);
    assert_int_equal(flash_slots_write(&sim.dev, table2, PAYLOAD_BYTES, NULL), FLASH_ERR_READ);
    sim.fail_reads = false;
    assert_active(0, 1, table1, PAYLOAD_BYTES);
    uint8_t small[8];
    assert_int_equal(flash_slots_scan(&sim.dev, &scan), FLASH_OK);
    assert_int_equal(flash_slots_read_payload(&sim.dev, &scan, 0, small, sizeof small),
                     FLASH_ERR_BUFFER);
}

/* Every geometry rule at its boundary: a zero or non-power-of-two program unit, an erase block
 * that is no multiple of it, a program unit as large as the header (allowed), a slot exactly
 * the header's size (refused: no room for a payload). */
static void test_geometry_boundaries(void **state)
{
    (void)state;
    nor_sim_t g;
    nor_sim_init(&g, mem, DEV_BYTES, ERASE_BYTES, HDR); /* program unit == header: allowed */
    assert_int_equal(flash_slots_slot_bytes(&g.dev), SLOT_BYTES);
    nor_sim_init(&g, mem, DEV_BYTES, ERASE_BYTES, 0);
    assert_int_equal(flash_slots_slot_bytes(&g.dev), 0);
    nor_sim_init(&g, mem, DEV_BYTES, 0, 1);
    assert_int_equal(flash_slots_slot_bytes(&g.dev), 0);
    assert_int_equal(flash_slots_capacity(&g.dev), 0);
    nor_sim_init(&g, mem, 16000, 1000, 16); /* 1000 is no multiple of 16 */
    assert_int_equal(flash_slots_slot_bytes(&g.dev), 0);
    nor_sim_init(&g, mem, 2 * HDR, HDR, 1); /* a slot of exactly one header */
    assert_int_equal(flash_slots_slot_bytes(&g.dev), 0);
    nor_sim_init(&g, mem, 4 * HDR, 1, 1); /* one-byte erase blocks: slots of 2 headers */
    assert_int_equal(flash_slots_slot_bytes(&g.dev), 2 * HDR);
    assert_int_equal(flash_slots_capacity(&g.dev), HDR);
}

/* Rewrite one little-endian field of slot 0's header and reseal the header CRC. */
static void poke_header(uint32_t off, uint32_t bytes, uint32_t value)
{
    for (uint32_t i = 0; i < bytes; i++) {
        mem[off + i] = (uint8_t)(value >> (8u * i));
    }
    put_le32(mem + 28, crc32_bitwise(mem, 28));
}

static flash_slot_state_t slot0_state(void)
{
    flash_slots_t scan;
    (void)flash_slots_scan(&sim.dev, &scan);
    return scan.slot[0].state;
}

/* Each header field is checked on its own, with a header CRC that matches. */
static void test_each_header_field_is_checked(void **state)
{
    (void)state;
    static const struct {
        uint32_t off, bytes, value;
    } bad[] = {
        {0, 4, 0x4C53544Du},            /* magic "MTSL" */
        {4, 2, 0x0101u},                /* version 257 (the high byte counts) */
        {6, 2, HDR + 0x100u},           /* header bytes */
        {20, 4, SLOT_BYTES + 1u},       /* slot bytes */
        {24, 4, 1u},                    /* reserved */
        {12, 4, 0u},                    /* empty payload */
        {12, 4, SLOT_BYTES - HDR + 1u}, /* a payload one byte larger than the slot holds */
    };
    static uint8_t pristine[HDR];
    write_ok(table1, PAYLOAD_BYTES, 0);
    memcpy(pristine, mem, HDR);
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        memcpy(mem, pristine, HDR);
        poke_header(bad[i].off, bad[i].bytes, bad[i].value);
        assert_int_equal(slot0_state(), FLASH_SLOT_BAD_HEADER);
    }
    /* a payload filling the slot exactly is a valid header (its CRC then fails) */
    memcpy(mem, pristine, HDR);
    poke_header(12, 4, SLOT_BYTES - HDR);
    assert_int_equal(slot0_state(), FLASH_SLOT_BAD_PAYLOAD);
    /* one programmed byte at the very start is a written header, not an erased one */
    memset(mem, 0xFF, HDR);
    mem[0] = 0x00;
    assert_int_equal(slot0_state(), FLASH_SLOT_BAD_HEADER);
}

static void test_read_payload_bounds(void **state)
{
    (void)state;
    write_ok(table1, PAYLOAD_BYTES, 0);
    flash_slots_t scan;
    assert_int_equal(flash_slots_scan(&sim.dev, &scan), FLASH_OK);
    static uint8_t buf[PAYLOAD_BYTES];
    assert_int_equal(flash_slots_read_payload(&sim.dev, &scan, FLASH_SLOT_COUNT, buf, sizeof buf),
                     FLASH_ERR_NO_VALID_SLOT);
    assert_int_equal(flash_slots_read_payload(&sim.dev, &scan, 0, buf, PAYLOAD_BYTES), FLASH_OK);
    assert_int_equal(flash_slots_read_payload(&sim.dev, &scan, 0, buf, PAYLOAD_BYTES - 1),
                     FLASH_ERR_BUFFER);
    mem[HDR] ^= 0x40u; /* changed after the scan: the read-back CRC catches it */
    assert_int_equal(flash_slots_read_payload(&sim.dev, &scan, 0, buf, sizeof buf),
                     FLASH_ERR_VERIFY);
}

/* A read that fails after the header, inside the payload CRC, is a read error, not a bad slot. */
static void test_read_error_inside_the_payload(void **state)
{
    (void)state;
    write_ok(table1, PAYLOAD_BYTES, 0);
    flash_slots_t scan;
    sim.reads_left = 2; /* the header and the first payload chunk */
    assert_int_equal(flash_slots_scan(&sim.dev, &scan), FLASH_ERR_READ);
    sim.reads_left = 0;
    assert_int_equal(flash_slots_write(&sim.dev, table2, PAYLOAD_BYTES, NULL), FLASH_ERR_READ);
    sim.reads_left = NOR_SIM_UNLIMITED;
    assert_active(0, 1, table1, PAYLOAD_BYTES);
    /* in the last slot's payload: slot A's header and 12 chunks, B's header and one chunk */
    write_ok(table2, PAYLOAD_BYTES, 1);
    sim.reads_left = 1 + 12 + 1 + 1;
    assert_int_equal(flash_slots_scan(&sim.dev, &scan), FLASH_ERR_READ);
    sim.reads_left = NOR_SIM_UNLIMITED;
    assert_int_equal(flash_slots_scan(&sim.dev, &scan), FLASH_OK);
    static uint8_t buf[PAYLOAD_BYTES];
    sim.reads_left = 0;
    assert_int_equal(flash_slots_read_payload(&sim.dev, &scan, 1, buf, sizeof buf), FLASH_ERR_READ);
}

/* Reads failing inside a write: in the read-back of the payload, and in the rescan after the
 * commit (an empty device: the first scan reads two headers, the read-back 12 chunks). */
static void test_read_errors_inside_a_write(void **state)
{
    (void)state;
    sim.reads_left = 2;
    assert_int_equal(flash_slots_write(&sim.dev, table1, PAYLOAD_BYTES, NULL), FLASH_ERR_READ);
    setup_erased(NULL);
    sim.reads_left = 2 + 12;
    assert_int_equal(flash_slots_write(&sim.dev, table1, PAYLOAD_BYTES, NULL), FLASH_ERR_READ);
    sim.reads_left = NOR_SIM_UNLIMITED;
    assert_active(0, 1, table1, PAYLOAD_BYTES); /* committed: only its confirmation failed */
}

/* Power lost while programming the payload is a write error, and nothing is committed. */
static void test_power_loss_in_the_payload_is_a_write_error(void **state)
{
    (void)state;
    sim.budget = 4 * ERASE_BYTES + 100; /* the 3072-byte erase, then 1124 of 3000 payload bytes */
    assert_int_equal(flash_slots_write(&sim.dev, table1, PAYLOAD_BYTES, NULL), FLASH_ERR_WRITE);
    nor_sim_t fresh;
    nor_sim_init(&fresh, mem, DEV_BYTES, ERASE_BYTES, 1);
    flash_slots_t scan;
    assert_int_equal(flash_slots_scan(&fresh.dev, &scan), FLASH_ERR_NO_VALID_SLOT);
}

/* Payloads shorter than one program unit, and a first byte that does not program. */
static void test_short_payloads_and_a_stuck_first_byte(void **state)
{
    (void)state;
    write_ok(table1, 1, 0);
    assert_active(0, 1, table1, 1);
    nor_sim_init(&sim, mem, DEV_BYTES, ERASE_BYTES, 8);
    write_ok(table2, 5, 1); /* only a padded tail */
    assert_active(1, 2, table2, 5);
    sim.stuck_offset = HDR; /* slot A's first payload byte */
    table3[0] = 0x00;
    assert_int_equal(flash_slots_write(&sim.dev, table3, PAYLOAD_BYTES, NULL), FLASH_ERR_VERIFY);
    assert_int_equal(mem[0] & mem[1], 0xFF); /* refused before the header: nothing committed */
    sim.stuck_offset = -1;
    assert_active(1, 2, table2, 5);
}

/* A header byte that does not program: only the rescan after the commit can see it. */
static void test_a_header_that_does_not_commit_is_a_verify_error(void **state)
{
    (void)state;
    sim.stuck_offset = 0; /* the 'L' of the magic */
    assert_int_equal(flash_slots_write(&sim.dev, table1, PAYLOAD_BYTES, NULL), FLASH_ERR_VERIFY);
    sim.stuck_offset = -1;
    flash_slots_t scan;
    assert_int_equal(flash_slots_scan(&sim.dev, &scan), FLASH_ERR_NO_VALID_SLOT);
}

static void test_every_status_and_state_has_a_name(void **state)
{
    (void)state;
    const flash_status_t statuses[] = {FLASH_OK, FLASH_ERR_GEOMETRY, FLASH_ERR_TOO_LARGE,
                                       FLASH_ERR_READ, FLASH_ERR_ERASE, FLASH_ERR_WRITE,
                                       FLASH_ERR_VERIFY, FLASH_ERR_NO_VALID_SLOT,
                                       FLASH_ERR_BUFFER};
    const char *seen[sizeof statuses / sizeof statuses[0]];
    for (size_t i = 0; i < sizeof statuses / sizeof statuses[0]; i++) {
        seen[i] = flash_status_name(statuses[i]);
        assert_null(strstr(seen[i], "unknown"));
        for (size_t j = 0; j < i; j++) {
            assert_string_not_equal(seen[i], seen[j]);
        }
    }
    assert_non_null(strstr(flash_status_name((flash_status_t)99), "unknown"));
    const flash_slot_state_t states[] = {FLASH_SLOT_ERASED, FLASH_SLOT_VALID,
                                         FLASH_SLOT_BAD_HEADER, FLASH_SLOT_BAD_PAYLOAD};
    for (size_t i = 0; i < sizeof states / sizeof states[0]; i++) {
        assert_null(strstr(flash_slot_state_name(states[i]), "unknown"));
    }
    assert_non_null(strstr(flash_slot_state_name((flash_slot_state_t)99), "unknown"));
}

int main(void)
{
    const char *const seed_env = getenv("LATCTL_TEST_SEED");
    rng_state = seed_env != NULL ? (uint32_t)strtoul(seed_env, NULL, 0) : (uint32_t)time(NULL);
    if (rng_state == 0u) {
        rng_state = 1u;
    }
    printf("test_flash_slots: LATCTL_TEST_SEED=%u\n", rng_state);
    fill_random(table1, sizeof table1);
    fill_random(table2, sizeof table2);
    fill_random(table3, sizeof table3);
    const struct CMUnitTest tests[] = {
        cmocka_unit_test_setup(test_geometry, setup_erased),
        cmocka_unit_test_setup(test_empty_device_has_no_valid_slot, setup_erased),
        cmocka_unit_test_setup(test_header_matches_documented_layout, setup_erased),
        cmocka_unit_test_setup(test_writes_alternate_and_never_touch_the_active_slot, setup_erased),
        cmocka_unit_test_setup(test_refuses_empty_and_oversized_payloads_without_touching_flash,
                               setup_erased),
        cmocka_unit_test_setup(test_power_loss_with_one_valid_slot, setup_erased),
        cmocka_unit_test_setup(test_power_loss_overwriting_the_older_slot, setup_erased),
        cmocka_unit_test_setup(test_any_corrupt_byte_of_the_active_slot_falls_back, setup_erased),
        cmocka_unit_test_setup(test_none_valid_is_an_error, setup_erased),
        cmocka_unit_test_setup(test_sequence_number_wraps, setup_erased),
        cmocka_unit_test_setup(test_program_granularity_pads_the_tail, setup_erased),
        cmocka_unit_test_setup(test_failed_readback_keeps_the_previous_table, setup_erased),
        cmocka_unit_test_setup(test_read_errors_are_reported, setup_erased),
        cmocka_unit_test_setup(test_geometry_boundaries, setup_erased),
        cmocka_unit_test_setup(test_each_header_field_is_checked, setup_erased),
        cmocka_unit_test_setup(test_read_payload_bounds, setup_erased),
        cmocka_unit_test_setup(test_read_error_inside_the_payload, setup_erased),
        cmocka_unit_test_setup(test_power_loss_in_the_payload_is_a_write_error, setup_erased),
        cmocka_unit_test_setup(test_short_payloads_and_a_stuck_first_byte, setup_erased),
        cmocka_unit_test_setup(test_every_status_and_state_has_a_name, setup_erased),
        cmocka_unit_test_setup(test_a_header_that_does_not_commit_is_a_verify_error, setup_erased),
        cmocka_unit_test_setup(test_read_errors_inside_a_write, setup_erased),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
