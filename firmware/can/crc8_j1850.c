/* crc8_j1850.c — CRC-8/SAE-J1850, bitwise (see crc8_j1850.h). */
#include "crc8_j1850.h"

#define CRC8_J1850_POLY 0x1Du

uint8_t crc8_j1850_update(uint8_t crc, const uint8_t *data, size_t len)
{
    uint8_t reg = crc; /* the shift register, started from the caller's value */
    for (size_t i = 0; i < len; ++i) {
        reg = (uint8_t)(reg ^ data[i]);
        for (unsigned bit = 0; bit < 8u; ++bit) {
            /* MSB first (not reflected): shift out the top bit, fold the polynomial in if it was 1. */
            const uint8_t top = (uint8_t)(reg & 0x80u);
            reg = (uint8_t)(reg << 1);
            if (top != 0u) {
                reg = (uint8_t)(reg ^ CRC8_J1850_POLY);
            }
        }
    }
    return reg;
}

uint8_t crc8_j1850(const uint8_t *data, size_t len)
{
    return (uint8_t)(crc8_j1850_update(CRC8_J1850_INIT, data, len) ^ CRC8_J1850_XOROUT);
}
