"""The built-in table in latctld: section .latctl_gain_table, read with binutils, and swapped.

The section is read with `objcopy --dump-section` and `readelf` (not with the program's own
code), then swapped with `objcopy --update-section` as firmware/flash/README.md documents, and
latctld `--table builtin` must take whatever the section holds through the same checks as a
file: a broken table or one solved for another vehicle is refused (exit 2), a good one passes
to the next start-up step (the CAN interface, absent here: exit 3).
"""
from __future__ import annotations

import re
import subprocess
from pathlib import Path

from slot_image import REPO, vehicle_variant

LATCTLD = REPO / "build" / "bin" / "latctld"
LATCTL_TABLE = REPO / "build" / "bin" / "latctl-table"
TABLE = REPO / "tables" / "sedan.bin"
VARIANT = REPO / "build" / "tests" / "flash" / "variant.bin"
VEHICLE = REPO / "tables" / "sedan.toml"
SECTION = ".latctl_gain_table"
SECTION_BYTES = 65536
NO_CAN = "nocan0"  # an interface that does not exist: start-up stops right after the table


def run_builtin(daemon: Path) -> subprocess.CompletedProcess:
    return subprocess.run([str(daemon), "--table", "builtin", "--vehicle", str(VEHICLE),
                           "--can", NO_CAN, "--no-rt"], capture_output=True, text=True,
                          timeout=30)


def swapped(table: bytes, tmp_path: Path) -> Path:
    section = tmp_path / "section.bin"
    section.write_bytes(table.ljust(SECTION_BYTES, b"\0"))
    out = tmp_path / "latctld.swapped"
    subprocess.run(["objcopy", "--update-section", f"{SECTION}={section}", str(LATCTLD),
                    str(out)], check=True)
    return out


def test_latctld_holds_the_default_table_in_a_read_only_section(tmp_path: Path):
    dumped = tmp_path / "dumped.bin"
    subprocess.run(["objcopy", "--dump-section", f"{SECTION}={dumped}", str(LATCTLD),
                    str(tmp_path / "copy")], check=True)
    data, table = dumped.read_bytes(), TABLE.read_bytes()
    assert len(data) == SECTION_BYTES
    assert data[:len(table)] == table and set(data[len(table):]) == {0}
    sections = subprocess.run(["readelf", "-SW", str(LATCTLD)], capture_output=True, text=True,
                              check=True).stdout
    m = re.search(rf"\s{re.escape(SECTION)}\s+PROGBITS\s+\S+\s+\S+\s+(\S+)\s+\S+\s+(\S+)",
                  sections)
    assert m, sections
    assert int(m.group(1), 16) == SECTION_BYTES
    assert m.group(2) == "A"  # allocated, not writable, not executable


def test_latctld_builtin_passes_the_table_checks():
    r = run_builtin(LATCTLD)
    assert r.returncode == 3 and NO_CAN in r.stderr, r.stderr


def test_a_swapped_in_table_is_used(tmp_path: Path):
    assert run_builtin(swapped(VARIANT.read_bytes(), tmp_path)).returncode == 3
    broken = bytearray(TABLE.read_bytes())
    broken[len(broken) // 2] ^= 0x20
    r = run_builtin(swapped(bytes(broken), tmp_path))
    assert r.returncode == 2 and "builtin" in r.stderr and "CRC mismatch" in r.stderr, r.stderr


def test_a_swapped_in_table_for_another_vehicle_is_refused(tmp_path: Path):
    other_toml = vehicle_variant(VEHICLE, "m", tmp_path / "other.toml")
    other_bin = tmp_path / "other.bin"
    subprocess.run([str(LATCTL_TABLE), "gen", str(other_toml), "-o", str(other_bin)], check=True,
                   capture_output=True)
    r = run_builtin(swapped(other_bin.read_bytes(), tmp_path))
    assert r.returncode == 2 and "another vehicle" in r.stderr and "m:" in r.stderr, r.stderr
