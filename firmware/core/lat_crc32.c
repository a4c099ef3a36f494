/* lat_crc32.c — nibble-table CRC-32 (see lat_crc32.h). */
#include "lat_crc32.h"

uint32_t lat_crc32_update(uint32_t crc, const void *data, size_t len)
{
    /* CRC of each 4-bit value under the reflected polynomial 0xEDB88320: a 64-byte table is
     * the usual compromise between the 1 KiB byte table and eight shifts per byte. */
    static const uint32_t crc32_nibble[16] = {
        0x00000000u, 0x1DB71064u, 0x3B6E20C8u, 0x26D930ACu, 0x76DC4190u, 0x6B6B51F4u,
        0x4DB26158u, 0x5005713Cu, 0xEDB88320u, 0xF00F9344u, 0xD6D6A3E8u, 0xCB61B38Cu,
        0x9B64C2B0u, 0x86D3D2D4u, 0xA00AE278u, 0xBDBDF21Cu,
    };
    const uint8_t *p = data;
    uint32_t c = ~crc;
    for (size_t i = 0; i < len; i++) {
        c ^= p[i];
        c = (c >> 4) ^ crc32_nibble[c & 0x0Fu];
        c = (c >> 4) ^ crc32_nibble[c & 0x0Fu];
    }
    return ~c;
}
