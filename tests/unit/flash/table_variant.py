#!/usr/bin/env python3
"""Write a second valid gain table: the input with every gain scaled by 1.25, CRC resealed.

Used where a test needs two different tables that both pass validation (A/B slots, swapping the
built-in section, telling from the steering which slot the daemon used). The header (vehicle,
Q/R, grid) is unchanged, so it still matches the same vehicle file; the rows and the trailing
CRC-32 (zlib) differ.

usage: table_variant.py IN.bin OUT.bin
"""
import struct
import sys
import zlib

ROW_BYTES = 16
CRC_BYTES = 4
SCALE = 1.25


def variant(table: bytes) -> bytes:
    body = bytearray(table[:-CRC_BYTES])
    if zlib.crc32(bytes(body)) != struct.unpack_from("<I", table, len(body))[0]:
        raise ValueError("input table fails its own CRC")
    header_bytes, _, n_rows = struct.unpack_from("<HII", body, 6)
    for row in range(header_bytes, header_bytes + n_rows * ROW_BYTES, ROW_BYTES):
        gains = struct.unpack_from("<4f", body, row)
        struct.pack_into("<4f", body, row, *(g * SCALE for g in gains))
    return bytes(body) + struct.pack("<I", zlib.crc32(bytes(body)))


def main() -> int:
    if len(sys.argv) != 3:
        print(__doc__.strip().splitlines()[-1], file=sys.stderr)
        return 1
    with open(sys.argv[1], "rb") as f:
        data = f.read()
    out = variant(data)
    if out == data:
        print("table_variant: every gain is zero, nothing to change", file=sys.stderr)
        return 1
    with open(sys.argv[2], "wb") as f:
        f.write(out)
    return 0


if __name__ == "__main__":
    sys.exit(main())
