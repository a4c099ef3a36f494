/*
 * crc8_j1850.h — CRC-8/SAE-J1850, the checksum of every latctl CAN frame.
 *
 * Parameters (Rocksoft model): width 8, poly 0x1D, init 0xFF, refin = refout = false,
 * xorout 0xFF; check("123456789") = 0x4B. Pure, re-entrant, no state, no allocation.
 */
#ifndef CRC8_J1850_H
#define CRC8_J1850_H

#include <stddef.h>
#include <stdint.h>

/** The check value: crc8_j1850("123456789", 9). */
#define CRC8_J1850_CHECK 0x4Bu

/**
 * CRC-8/SAE-J1850 of `len` bytes at `data` (data may be NULL when len is 0: result 0x00).
 * Cost: 8 shift/xor steps per byte, no table (9 bytes per CAN frame).
 */
uint8_t crc8_j1850(const uint8_t *data, size_t len);

/**
 * Continue a CRC over more bytes. `crc` is the raw register (start with CRC8_J1850_INIT; finish
 * with `^ CRC8_J1850_XOROUT`), so a message split over buffers gives the same result as one call.
 */
#define CRC8_J1850_INIT 0xFFu
#define CRC8_J1850_XOROUT 0xFFu
uint8_t crc8_j1850_update(uint8_t crc, const uint8_t *data, size_t len);

#endif /* CRC8_J1850_H */
