"""An independent reader of the A/B slot layout (firmware/flash/README.md) for the flash tests.

It decodes slot images with struct and zlib only, so the tests check latctl-flash's output
against the documented format rather than against the C code's own reading of it. It also runs
latctl-flash and parses its `info` lines.
"""
from __future__ import annotations

import re
import struct
import subprocess
import zlib
from dataclasses import dataclass
from pathlib import Path

REPO = Path(__file__).resolve().parents[3]
LATCTL_FLASH = REPO / "build" / "bin" / "latctl-flash"
HEADER = struct.Struct("<4sHHIIIIII")  # magic version hdr seq len crc slot_bytes reserved hcrc
HEADER_BYTES = 32
MAGIC = b"LTSL"


@dataclass
class Slot:
    name: str
    offset: int
    valid: bool
    sequence: int | None
    payload: bytes | None


def slot_bytes(size: int, erase: int) -> int:
    return size // (2 * erase) * erase


def read_slots(image: bytes, erase: int) -> list[Slot]:
    """Both slots of an image whose device had erase blocks of `erase` bytes."""
    sb = slot_bytes(len(image), erase)
    out = []
    for i, name in enumerate("AB"):
        off = i * sb
        raw = image[off:off + HEADER_BYTES]
        magic, version, hdr, seq, n, crc, sbytes, reserved, hcrc = HEADER.unpack(raw)
        ok = (magic == MAGIC and version == 1 and hdr == HEADER_BYTES and sbytes == sb
              and reserved == 0 and hcrc == zlib.crc32(raw[:28]) and 0 < n <= sb - HEADER_BYTES)
        payload = image[off + HEADER_BYTES:off + HEADER_BYTES + n] if ok else None
        ok = ok and zlib.crc32(payload) == crc
        out.append(Slot(name, off, ok, seq if ok else None, payload if ok else None))
    return out


def newer(a: int, b: int) -> bool:
    """Serial-number order of the sequence numbers (they may wrap)."""
    return a != b and (a - b) % 2**32 < 2**31


def active_slot(image: bytes, erase: int) -> Slot | None:
    valid = [s for s in read_slots(image, erase) if s.valid]
    if len(valid) == 2:
        return valid[1] if newer(valid[1].sequence, valid[0].sequence) else valid[0]
    return valid[0] if valid else None


def run_flash(*args: str | Path, check: bool = False) -> subprocess.CompletedProcess:
    return subprocess.run([str(LATCTL_FLASH), *map(str, args)], capture_output=True, text=True,
                          check=check, timeout=120)


def vehicle_variant(vehicle: Path, key: str, out: Path) -> Path:
    """A copy of a vehicle file with the number `key = x` changed to 1.5·x, so a table solved
    for the original no longer matches it, whatever the original's values are."""
    def scaled(m: re.Match) -> str:
        return f"{key} = {float(m.group(1)) * 1.5!r} "
    text, n = re.subn(rf"^{key}\s*=\s*([-+0-9.eE]+)", scaled, vehicle.read_text(), flags=re.M)
    assert n == 1, f"{vehicle} has no single numeric '{key} =' line"
    out.write_text(text)
    return out


INFO_ACTIVE = re.compile(r"^active: ([AB]), sequence (\d+)", re.M)


def info_active(device: str | Path) -> tuple[str, int] | None:
    """(slot name, sequence) that `latctl-flash info` reports active, None for 'active: none'."""
    r = run_flash("info", device)
    m = INFO_ACTIVE.search(r.stdout)
    if m is None:
        assert "active: none" in r.stdout and r.returncode == 3, (r.stdout, r.stderr)
        return None
    assert r.returncode == 0, r.stderr
    return m.group(1), int(m.group(2))
