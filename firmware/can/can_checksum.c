/* can_checksum.c — CRC-8/SAE-J1850 over frame ID + payload (see can_checksum.h). */
#include "can_checksum.h"

#include "crc8_j1850.h"

_Static_assert(CAN_CHECKSUM_BYTE == CAN_FRAME_DLC - 1u, "the CRC covers the bytes before the checksum");

uint8_t can_checksum_compute(uint32_t can_id, const uint8_t payload[CAN_FRAME_DLC])
{
    const uint8_t id_be[2] = {(uint8_t)((can_id >> 8) & 0xFFu), (uint8_t)(can_id & 0xFFu)};
    uint8_t crc = crc8_j1850_update(CRC8_J1850_INIT, id_be, sizeof id_be);
    /* The checksum byte is the last one, so "all but it" is the prefix before it. */
    crc = crc8_j1850_update(crc, payload, CAN_CHECKSUM_BYTE);
    return (uint8_t)(crc ^ CRC8_J1850_XOROUT);
}

bool can_checksum_matches(uint32_t can_id, const uint8_t payload[CAN_FRAME_DLC])
{
    return payload[CAN_CHECKSUM_BYTE] == can_checksum_compute(can_id, payload);
}
