/*
 * can_checksum.h — the CHECKSUM byte of every latctl frame (dbc/latctl.dbc):
 * CRC-8/SAE-J1850 over the 11-bit frame ID as two big-endian bytes [id >> 8, id & 0xFF]
 * followed by every payload byte except the checksum byte, which is byte CAN_CHECKSUM_BYTE.
 * (The checksum's place is part of the CAN matrix; tests/python/test_dbc_codec.py checks that
 * every message's CHECKSUM signal in the DBC occupies exactly that byte.)
 */
#ifndef CAN_CHECKSUM_H
#define CAN_CHECKSUM_H

#include <stdbool.h>
#include <stdint.h>

/** Payload length of every latctl frame (classic CAN, DLC 8). */
#define CAN_FRAME_DLC 8u

/** Index of the CHECKSUM byte in the payload. */
#define CAN_CHECKSUM_BYTE 7u

/** The checksum `payload` must carry for frame `can_id` (11-bit). Reads payload[0..6]. O(9 bytes). */
uint8_t can_checksum_compute(uint32_t can_id, const uint8_t payload[CAN_FRAME_DLC]);

/** True when payload[CAN_CHECKSUM_BYTE] equals can_checksum_compute(can_id, payload). */
bool can_checksum_matches(uint32_t can_id, const uint8_t payload[CAN_FRAME_DLC]);

#endif /* CAN_CHECKSUM_H */
