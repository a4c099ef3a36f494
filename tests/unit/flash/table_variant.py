#!/usr/bin/env python3
"""Write a second valid gain table: the input with its last row's gains scaled, CRC resealed.

Used where a test needs two different tables that both pass validation (A/B slots, swapping the
built-in section). The header (vehicle, Q/R, grid) is unchanged, so it still matches the same
vehicle file; only the bytes of the last row and the trailing CRC-32 (zlib) differ.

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
    row = len(body) - ROW_BYTES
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
        print("table_variant: the last row is all zero, nothing to change", file=sys.stderr)
        return 1
    with open(sys.argv[2], "wb") as f:
        f.write(out)
    return 0


if __name__ == "__main__":
    sys.exit(main())
