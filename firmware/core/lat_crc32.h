/*
 * lat_crc32.h — CRC-32 (IEEE 802.3, reflected polynomial 0xEDB88320), bit-identical to
 * zlib's crc32(): init 0xFFFFFFFF, final XOR 0xFFFFFFFF, check value "123456789" → 0xCBF43926.
 */
#ifndef LAT_CRC32_H
#define LAT_CRC32_H

#include <stddef.h>
#include <stdint.h>

/**
 * Continue a CRC-32 over `len` bytes at `data` (may be NULL when len = 0). Start a new CRC with
 * crc = 0, exactly like zlib: lat_crc32_update(lat_crc32_update(0, a, n), b, m) is the CRC of
 * a‖b. Pure and re-entrant. Cost: two 16-entry table lookups per byte (no 1 KiB table, so it
 * fits small flash), O(len).
 */
uint32_t lat_crc32_update(uint32_t crc, const void *data, size_t len);

#endif /* LAT_CRC32_H */
