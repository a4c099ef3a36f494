/* flash_slots.c — A/B table slots with a sequence number (layout and protocol in flash_slots.h). */
#include "flash_slots.h"

#include <stdbool.h>
#include <string.h>

#include "lat_crc32.h"

enum {
    OFF_MAGIC = 0,
    OFF_VERSION = 4,
    OFF_HEADER_BYTES = 6,
    OFF_SEQUENCE = 8,
    OFF_PAYLOAD_BYTES = 12,
    OFF_PAYLOAD_CRC = 16,
    OFF_SLOT_BYTES = 20,
    OFF_RESERVED = 24,
    OFF_HEADER_CRC = 28,
    MAGIC_BYTES = 4,
    /* Reads are streamed through a stack buffer this size: small enough for an MCU task. */
    CHUNK_BYTES = 256,
};

static uint32_t get_u16(const uint8_t *p) { return (uint32_t)p[0] | (uint32_t)p[1] << 8; }

static uint32_t get_u32(const uint8_t *p)
{
    return (uint32_t)p[0] | (uint32_t)p[1] << 8 | (uint32_t)p[2] << 16 | (uint32_t)p[3] << 24;
}

static void put_u16(uint8_t *p, uint32_t v)
{
    p[0] = (uint8_t)v;
    p[1] = (uint8_t)(v >> 8);
}

static void put_u32(uint8_t *p, uint32_t v)
{
    p[0] = (uint8_t)v;
    p[1] = (uint8_t)(v >> 8);
    p[2] = (uint8_t)(v >> 16);
    p[3] = (uint8_t)(v >> 24);
}

static bool is_power_of_two(uint32_t v) { return v != 0u && (v & (v - 1u)) == 0u; }

uint32_t flash_slots_slot_bytes(const flash_dev_t *dev)
{
    if (dev->erase_bytes == 0u || !is_power_of_two(dev->write_bytes) ||
        dev->write_bytes > FLASH_SLOT_HEADER_BYTES || dev->erase_bytes % dev->write_bytes != 0u) {
        return 0;
    }
    const uint32_t blocks_per_slot = dev->size_bytes / dev->erase_bytes / FLASH_SLOT_COUNT;
    const uint32_t slot_bytes = blocks_per_slot * dev->erase_bytes;
    return slot_bytes > FLASH_SLOT_HEADER_BYTES ? slot_bytes : 0u;
}

uint32_t flash_slots_capacity(const flash_dev_t *dev)
{
    const uint32_t slot_bytes = flash_slots_slot_bytes(dev);
    return slot_bytes == 0u ? 0u : slot_bytes - FLASH_SLOT_HEADER_BYTES;
}

/* True when sequence a was written after b (RFC 1982 serial-number order, so it may wrap). */
static bool sequence_newer(uint32_t a, uint32_t b) { return a != b && a - b < 0x80000000u; }

static bool payload_crc(const flash_dev_t *dev, uint32_t offset, uint32_t len, uint32_t *crc)
{
    uint8_t chunk[CHUNK_BYTES];
    uint32_t c = 0;
    uint32_t done = 0;
    while (done < len) {
        const uint32_t n = len - done < CHUNK_BYTES ? len - done : CHUNK_BYTES;
        if (!dev->read(dev->ctx, offset + done, chunk, n)) {
            return false;
        }
        c = lat_crc32_update(c, chunk, n);
        done += n;
    }
    *crc = c;
    return true;
}

static bool header_erased(const uint8_t *h)
{
    for (uint32_t i = 0; i < FLASH_SLOT_HEADER_BYTES; i++) {
        if (h[i] != FLASH_ERASED_BYTE) {
            return false;
        }
    }
    return true;
}

static flash_slot_state_t decode_header(const uint8_t *h, uint32_t slot_bytes,
                                        flash_slot_info_t *info)
{
    if (header_erased(h)) {
        return FLASH_SLOT_ERASED;
    }
    if (memcmp(&h[OFF_MAGIC], FLASH_SLOT_MAGIC, MAGIC_BYTES) != 0 ||
        get_u16(&h[OFF_VERSION]) != FLASH_SLOT_VERSION ||
        get_u16(&h[OFF_HEADER_BYTES]) != FLASH_SLOT_HEADER_BYTES ||
        get_u32(&h[OFF_HEADER_CRC]) != lat_crc32_update(0, h, OFF_HEADER_CRC)) {
        return FLASH_SLOT_BAD_HEADER;
    }
    const uint32_t payload_bytes = get_u32(&h[OFF_PAYLOAD_BYTES]);
    if (get_u32(&h[OFF_SLOT_BYTES]) != slot_bytes || get_u32(&h[OFF_RESERVED]) != 0u ||
        payload_bytes == 0u || payload_bytes > slot_bytes - FLASH_SLOT_HEADER_BYTES) {
        return FLASH_SLOT_BAD_HEADER;
    }
    info->sequence = get_u32(&h[OFF_SEQUENCE]);
    info->payload_bytes = payload_bytes;
    info->payload_crc = get_u32(&h[OFF_PAYLOAD_CRC]);
    return FLASH_SLOT_BAD_PAYLOAD; /* until the payload CRC is checked */
}

static bool scan_slot(const flash_dev_t *dev, uint32_t slot_bytes, flash_slot_info_t *info)
{
    uint8_t h[FLASH_SLOT_HEADER_BYTES];
    if (!dev->read(dev->ctx, info->offset_bytes, h, sizeof h)) {
        return false;
    }
    info->state = decode_header(h, slot_bytes, info);
    if (info->state == FLASH_SLOT_BAD_PAYLOAD) {
        uint32_t crc;
        if (!payload_crc(dev, info->offset_bytes + FLASH_SLOT_HEADER_BYTES, info->payload_bytes,
                         &crc)) {
            return false;
        }
        if (crc == info->payload_crc) {
            info->state = FLASH_SLOT_VALID;
        }
    }
    return true;
}

flash_status_t flash_slots_scan(const flash_dev_t *dev, flash_slots_t *out)
{
    (void)memset(out, 0, sizeof *out);
    out->active = FLASH_SLOT_COUNT;
    out->slot_bytes = flash_slots_slot_bytes(dev);
    if (out->slot_bytes == 0u) {
        return FLASH_ERR_GEOMETRY;
    }
    for (uint32_t i = 0; i < FLASH_SLOT_COUNT; i++) {
        flash_slot_info_t *const info = &out->slot[i];
        info->offset_bytes = i * out->slot_bytes;
        if (!scan_slot(dev, out->slot_bytes, info)) {
            return FLASH_ERR_READ;
        }
        if (info->state == FLASH_SLOT_VALID &&
            (out->active == FLASH_SLOT_COUNT ||
             sequence_newer(info->sequence, out->slot[out->active].sequence))) {
            out->active = i;
        }
    }
    return out->active == FLASH_SLOT_COUNT ? FLASH_ERR_NO_VALID_SLOT : FLASH_OK;
}

flash_status_t flash_slots_read_payload(const flash_dev_t *dev, const flash_slots_t *scan,
                                        uint32_t index, void *buf, size_t cap)
{
    if (index >= FLASH_SLOT_COUNT || scan->slot[index].state != FLASH_SLOT_VALID) {
        return FLASH_ERR_NO_VALID_SLOT;
    }
    const flash_slot_info_t *const info = &scan->slot[index];
    if (cap < info->payload_bytes) {
        return FLASH_ERR_BUFFER;
    }
    if (!dev->read(dev->ctx, info->offset_bytes + FLASH_SLOT_HEADER_BYTES, buf,
                   info->payload_bytes)) {
        return FLASH_ERR_READ;
    }
    return lat_crc32_update(0, buf, info->payload_bytes) == info->payload_crc ? FLASH_OK
                                                                               : FLASH_ERR_VERIFY;
}

/* Program len bytes at offset; a tail shorter than the write granularity is padded with the
 * erased value, so the padding reads back as never written. */
static bool write_padded(const flash_dev_t *dev, uint32_t offset, const uint8_t *src, uint32_t len)
{
    const uint32_t whole = len - len % dev->write_bytes;
    if (whole > 0u && !dev->write(dev->ctx, offset, src, whole)) {
        return false;
    }
    if (whole == len) {
        return true;
    }
    uint8_t tail[FLASH_SLOT_HEADER_BYTES];
    (void)memset(tail, FLASH_ERASED_BYTE, sizeof tail);
    (void)memcpy(tail, &src[whole], len - whole);
    return dev->write(dev->ctx, offset + whole, tail, dev->write_bytes);
}

static flash_status_t compare_with_device(const flash_dev_t *dev, uint32_t offset,
                                          const uint8_t *expected, uint32_t len)
{
    uint8_t chunk[CHUNK_BYTES];
    uint32_t done = 0;
    while (done < len) {
        const uint32_t n = len - done < CHUNK_BYTES ? len - done : CHUNK_BYTES;
        if (!dev->read(dev->ctx, offset + done, chunk, n)) {
            return FLASH_ERR_READ;
        }
        if (memcmp(chunk, &expected[done], n) != 0) {
            return FLASH_ERR_VERIFY;
        }
        done += n;
    }
    return FLASH_OK;
}

static void encode_header(uint8_t h[FLASH_SLOT_HEADER_BYTES], uint32_t sequence,
                          const void *payload, uint32_t len, uint32_t slot_bytes)
{
    (void)memcpy(&h[OFF_MAGIC], FLASH_SLOT_MAGIC, MAGIC_BYTES);
    put_u16(&h[OFF_VERSION], FLASH_SLOT_VERSION);
    put_u16(&h[OFF_HEADER_BYTES], FLASH_SLOT_HEADER_BYTES);
    put_u32(&h[OFF_SEQUENCE], sequence);
    put_u32(&h[OFF_PAYLOAD_BYTES], len);
    put_u32(&h[OFF_PAYLOAD_CRC], lat_crc32_update(0, payload, len));
    put_u32(&h[OFF_SLOT_BYTES], slot_bytes);
    put_u32(&h[OFF_RESERVED], 0);
    put_u32(&h[OFF_HEADER_CRC], lat_crc32_update(0, h, OFF_HEADER_CRC));
}

flash_status_t flash_slots_write(const flash_dev_t *dev, const void *payload, uint32_t len,
                                 flash_slots_t *after)
{
    const uint32_t capacity = flash_slots_capacity(dev);
    if (capacity == 0u) {
        return FLASH_ERR_GEOMETRY;
    }
    if (len == 0u || len > capacity) {
        return FLASH_ERR_TOO_LARGE;
    }
    flash_slots_t before;
    const flash_status_t scanned = flash_slots_scan(dev, &before);
    if (scanned != FLASH_OK && scanned != FLASH_ERR_NO_VALID_SLOT) {
        return scanned;
    }
    const bool have_active = before.active < FLASH_SLOT_COUNT;
    const uint32_t target = have_active ? 1u - before.active : 0u;
    const uint32_t sequence = have_active ? before.slot[before.active].sequence + 1u : 1u;
    const uint32_t offset = before.slot[target].offset_bytes;
    const uint32_t used = FLASH_SLOT_HEADER_BYTES + len;
    const uint32_t erase_len = (used + dev->erase_bytes - 1u) / dev->erase_bytes * dev->erase_bytes;

    if (!dev->erase(dev->ctx, offset, erase_len)) {
        return FLASH_ERR_ERASE;
    }
    if (!write_padded(dev, offset + FLASH_SLOT_HEADER_BYTES, payload, len)) {
        return FLASH_ERR_WRITE;
    }
    const flash_status_t payload_check =
        compare_with_device(dev, offset + FLASH_SLOT_HEADER_BYTES, payload, len);
    if (payload_check != FLASH_OK) {
        return payload_check;
    }
    /* The commit: only a complete, matching header makes this slot valid. */
    uint8_t h[FLASH_SLOT_HEADER_BYTES];
    encode_header(h, sequence, payload, len, before.slot_bytes);
    if (!dev->write(dev->ctx, offset, h, sizeof h)) {
        return FLASH_ERR_WRITE;
    }
    flash_slots_t confirm;
    const flash_status_t rescanned = flash_slots_scan(dev, &confirm);
    if (rescanned != FLASH_OK && rescanned != FLASH_ERR_NO_VALID_SLOT) {
        return rescanned;
    }
    if (confirm.active != target || confirm.slot[target].sequence != sequence) {
        return FLASH_ERR_VERIFY;
    }
    if (after != NULL) {
        *after = confirm;
    }
    return FLASH_OK;
}

const char *flash_status_name(flash_status_t status)
{
    switch (status) {
    case FLASH_OK: return "ok";
    case FLASH_ERR_GEOMETRY: return "device geometry unusable for two slots";
    case FLASH_ERR_TOO_LARGE: return "payload empty or larger than a slot";
    case FLASH_ERR_READ: return "device read failed";
    case FLASH_ERR_ERASE: return "device erase failed";
    case FLASH_ERR_WRITE: return "device write failed";
    case FLASH_ERR_VERIFY: return "read-back differs from what was written";
    case FLASH_ERR_NO_VALID_SLOT: return "no valid slot";
    case FLASH_ERR_BUFFER: return "buffer smaller than the payload";
    default: break;
    }
    return "unknown flash status";
}

const char *flash_slot_state_name(flash_slot_state_t state)
{
    switch (state) {
    case FLASH_SLOT_ERASED: return "erased";
    case FLASH_SLOT_VALID: return "valid";
    case FLASH_SLOT_BAD_HEADER: return "bad header";
    case FLASH_SLOT_BAD_PAYLOAD: return "bad payload CRC";
    default: break;
    }
    return "unknown slot state";
}
