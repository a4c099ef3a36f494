/*
 * test_crc8.c — CRC-8/SAE-J1850 against published vectors: the catalogue check value of
 * "123456789" and the test vectors of the AUTOSAR CRC library specification (SWS_CRC,
 * 8-bit SAE-J1850 table), plus the frame checksum rule of can_checksum.h on a hand-built frame.
 * (Random data against an independent Python implementation: tests/python/test_crc.py.)
 */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>

#include <cmocka.h>

#include "can_checksum.h"
#include "crc8_j1850.h"

static void check_value(void **state)
{
    (void)state;
    const uint8_t text[] = {'1', '2', '3', '4', '5', '6', '7', '8', '9'};
    assert_int_equal(crc8_j1850(text, sizeof text), 0x4B);
    assert_int_equal(CRC8_J1850_CHECK, 0x4B);
}

static void autosar_vectors(void **state)
{
    (void)state;
    static const struct {
        uint8_t data[9];
        size_t len;
        uint8_t crc;
    } vectors[] = {
        {{0x00, 0x00, 0x00, 0x00}, 4, 0x59},
        {{0xF2, 0x01, 0x83}, 3, 0x37},
        {{0x0F, 0xAA, 0x00, 0x55}, 4, 0x79},
        {{0x00, 0xFF, 0x55, 0x11}, 4, 0xB8},
        {{0x33, 0x22, 0x55, 0xAA, 0xBB, 0xCC, 0xDD, 0xEE, 0xFF}, 9, 0xCB},
        {{0x92, 0x6B, 0x55}, 3, 0x8C},
        {{0xFF, 0xFF, 0xFF, 0xFF}, 4, 0x74},
    };
    for (size_t i = 0; i < sizeof vectors / sizeof vectors[0]; ++i) {
        assert_int_equal(crc8_j1850(vectors[i].data, vectors[i].len), vectors[i].crc);
    }
}

static void empty_input_is_init_xor_out(void **state)
{
    (void)state;
    assert_int_equal(crc8_j1850(NULL, 0), CRC8_J1850_INIT ^ CRC8_J1850_XOROUT);
}

static void update_in_pieces_equals_one_call(void **state)
{
    (void)state;
    const uint8_t data[] = {0x33, 0x22, 0x55, 0xAA, 0xBB, 0xCC, 0xDD, 0xEE, 0xFF};
    for (size_t split = 0; split <= sizeof data; ++split) {
        uint8_t crc = crc8_j1850_update(CRC8_J1850_INIT, data, split);
        crc = crc8_j1850_update(crc, data + split, sizeof data - split);
        assert_int_equal(crc ^ CRC8_J1850_XOROUT, crc8_j1850(data, sizeof data));
    }
}

static void frame_checksum_covers_id_big_endian_then_bytes_0_to_6(void **state)
{
    (void)state;
    const uint8_t payload[CAN_FRAME_DLC] = {0x10, 0x20, 0x30, 0x40, 0x50, 0x60, 0x70, 0xAB};
    const uint8_t message[] = {0x02, 0x01, 0x10, 0x20, 0x30, 0x40, 0x50, 0x60, 0x70};
    assert_int_equal(can_checksum_compute(0x201u, payload), crc8_j1850(message, sizeof message));
    /* Byte 7 is the checksum itself: it does not enter the CRC. */
    uint8_t copy[CAN_FRAME_DLC];
    memcpy(copy, payload, sizeof copy);
    copy[CAN_CHECKSUM_BYTE] = (uint8_t)(payload[CAN_CHECKSUM_BYTE] ^ 0xFFu);
    assert_int_equal(can_checksum_compute(0x201u, copy), can_checksum_compute(0x201u, payload));
    copy[CAN_CHECKSUM_BYTE] = can_checksum_compute(0x201u, payload);
    assert_true(can_checksum_matches(0x201u, copy));
    assert_false(can_checksum_matches(0x200u, copy));
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(check_value),
        cmocka_unit_test(autosar_vectors),
        cmocka_unit_test(empty_input_is_init_xor_out),
        cmocka_unit_test(update_in_pieces_equals_one_call),
        cmocka_unit_test(frame_checksum_covers_id_big_endian_then_bytes_0_to_6),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
