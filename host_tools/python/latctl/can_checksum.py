"""CHECKSUM and COUNTER of the latctl CAN frames (dbc/latctl.dbc), in plain Python.

Written from the specification, not from the C layer (firmware/can/), so each can test the
other:
  * CHECKSUM: CRC-8/SAE-J1850 — poly 0x1D, init 0xFF, not reflected, xorout 0xFF; check value of
    b"123456789" is 0x4B — over the 11-bit frame ID as two big-endian bytes followed by every
    payload byte except the checksum byte (byte 7 in every latctl frame).
  * COUNTER: 4 bits, +1 mod 16 per frame sent. The receiver's policy (as latctld applies it,
    firmware/can/can_counter.h): the first frame is accepted; then last + 1 is OK, last again is a
    REPEAT (data discarded), last − 1 is LATE (an out-of-order older frame: discarded, the
    reference stays), anything else a SKIP (data used); each REPEAT/LATE/SKIP adds 1 to an
    error score, each OK takes 1 off (not below 0); the stream is faulted from a score of 5
    until the score is back to 0.
"""

from __future__ import annotations

from dataclasses import dataclass

CRC8_POLY = 0x1D
CRC8_INIT = 0xFF
CRC8_XOROUT = 0xFF
CRC8_CHECK = 0x4B  # crc8_j1850(b"123456789")

CHECKSUM_BYTE = 7
COUNTER_MODULUS = 16
COUNTER_FAULT_SCORE = 5


def _make_table() -> tuple[int, ...]:
    table = []
    for byte in range(256):
        reg = byte
        for _ in range(8):
            reg = ((reg << 1) ^ CRC8_POLY) if reg & 0x80 else (reg << 1)
            reg &= 0xFF
        table.append(reg)
    return tuple(table)


_TABLE = _make_table()


def crc8_j1850(data: bytes) -> int:
    """CRC-8/SAE-J1850 of `data` (0x00 for b"")."""
    reg = CRC8_INIT
    for byte in data:
        reg = _TABLE[reg ^ byte]
    return reg ^ CRC8_XOROUT


def frame_checksum(frame_id: int, payload: bytes, checksum_byte: int = CHECKSUM_BYTE) -> int:
    """The CHECKSUM a frame with this 11-bit ID and payload must carry."""
    if not 0 <= frame_id <= 0x7FF:
        raise ValueError(f"not an 11-bit CAN ID: {frame_id:#x}")
    body = bytes([frame_id >> 8, frame_id & 0xFF])
    body += bytes(b for i, b in enumerate(payload) if i != checksum_byte)
    return crc8_j1850(body)


def seal(frame_id: int, payload: bytes, checksum_byte: int = CHECKSUM_BYTE) -> bytes:
    """`payload` with its checksum byte set to frame_checksum()."""
    out = bytearray(payload)
    out[checksum_byte] = frame_checksum(frame_id, payload, checksum_byte)
    return bytes(out)


def checksum_ok(frame_id: int, payload: bytes, checksum_byte: int = CHECKSUM_BYTE) -> bool:
    """True when the payload's checksum byte is right for this ID."""
    return len(payload) > checksum_byte and \
        payload[checksum_byte] == frame_checksum(frame_id, payload, checksum_byte)


def next_counter(counter: int) -> int:
    """The COUNTER of the next frame a sender sends."""
    return (counter + 1) % COUNTER_MODULUS


def classify_counter(last: int | None, received: int) -> str:
    """'FIRST', 'OK', 'REPEAT', 'LATE' (last − 1: out of order), 'SKIP' or 'INVALID' (> 15)."""
    if not 0 <= received < COUNTER_MODULUS:
        return "INVALID"
    if last is None:
        return "FIRST"
    if received == next_counter(last):
        return "OK"
    if received == last:
        return "REPEAT"
    return "LATE" if next_counter(received) == last else "SKIP"


@dataclass
class CounterMonitor:
    """One received stream under the latctld policy, to predict when latctld faults it."""

    last: int | None = None
    score: int = 0
    faulted: bool = False

    def check(self, received: int) -> str:
        result = classify_counter(self.last, received)
        if result == "OK":
            self.score = max(0, self.score - 1)
            if self.score == 0:
                self.faulted = False
        elif result != "FIRST":
            self.score = min(COUNTER_FAULT_SCORE, self.score + 1)
            if self.score >= COUNTER_FAULT_SCORE:
                self.faulted = True
        if result not in ("INVALID", "LATE"):
            self.last = received
        return result
