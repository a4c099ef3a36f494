"""latctl-flash on image files: what it writes (decoded independently), what it refuses and why.

Runs on the host (image files need no MTD); tests/hil/test_flash_mtd.py does the same on a
real MTD partition. Tables: tables/sedan.bin and a variant of it (make test-unit-flash builds
build/tests/flash/variant.bin: same header, other gains).
"""
from __future__ import annotations

import zlib
from pathlib import Path

import pytest

from slot_image import REPO, active_slot, info_active, read_slots, run_flash, vehicle_variant

TABLE = REPO / "tables" / "sedan.bin"
VARIANT = REPO / "build" / "tests" / "flash" / "variant.bin"
VEHICLE = REPO / "tables" / "sedan.toml"
IMAGE_KIB = 128


@pytest.fixture
def image(tmp_path: Path) -> Path:
    return tmp_path / "flash.img"


def write(image: Path, table: Path | str, *extra: str):
    return run_flash("write", image, table, "--image-kib", str(IMAGE_KIB), *extra)


def test_write_then_alternate_slots_as_documented(image: Path):
    table, variant = TABLE.read_bytes(), VARIANT.read_bytes()
    assert table != variant
    assert write(image, TABLE).returncode == 0
    raw = image.read_bytes()
    assert len(raw) == IMAGE_KIB * 1024
    a, b = read_slots(raw, erase=len(raw) // 2)
    assert a.valid and a.sequence == 1 and a.payload == table
    assert not b.valid and set(raw[b.offset:]) == {0xFF}  # slot B never touched
    assert info_active(image) == ("A", 1)

    assert write(image, VARIANT).returncode == 0
    raw2 = image.read_bytes()
    assert raw2[:len(raw) // 2] == raw[:len(raw) // 2]  # the active slot A was not rewritten
    act = active_slot(raw2, erase=len(raw2) // 2)
    assert (act.name, act.sequence, act.payload) == ("B", 2, variant)
    assert info_active(image) == ("B", 2)

    assert write(image, "builtin").returncode == 0  # the built-in table is tables/sedan.bin
    act = active_slot(image.read_bytes(), erase=len(raw2) // 2)
    assert (act.name, act.sequence, act.payload) == ("A", 3, table)


def test_verify_compares_the_active_slot_with_a_table(image: Path):
    assert write(image, TABLE).returncode == 0
    ok = run_flash("verify", image, TABLE)
    assert ok.returncode == 0 and "identical" in ok.stdout
    assert run_flash("verify", image).returncode == 0
    bad = run_flash("verify", image, VARIANT)
    assert bad.returncode == 4 and "differs" in bad.stderr


def test_verify_and_info_report_an_empty_device(image: Path):
    image.write_bytes(b"\xff" * 4096)
    r = run_flash("verify", image)
    assert r.returncode == 3 and "no valid slot" in r.stderr
    assert info_active(image) is None


def test_refuses_a_table_failing_its_crc_and_leaves_the_device_alone(image: Path, tmp_path):
    assert write(image, TABLE).returncode == 0
    before = image.read_bytes()
    broken = bytearray(TABLE.read_bytes())
    broken[300] ^= 0x01
    bad = tmp_path / "broken.bin"
    bad.write_bytes(bytes(broken))
    assert zlib.crc32(bytes(broken[:-4])) != int.from_bytes(broken[-4:], "little")
    r = write(image, bad)
    assert r.returncode == 2
    assert "refusing" in r.stderr and "CRC mismatch" in r.stderr
    assert image.read_bytes() == before


def test_refuses_a_table_larger_than_a_slot(tmp_path: Path):
    small = tmp_path / "small.img"
    table = TABLE.read_bytes()
    kib = 2  # two 1 KiB slots, 992 bytes of payload each
    assert len(table) > 1024 - 32, "tables/sedan.bin is too small for this test's device"
    r = run_flash("write", small, TABLE, "--image-kib", str(kib))
    assert r.returncode == 2
    assert f"the table is {len(table)} bytes" in r.stderr and "at most 992" in r.stderr
    assert small.read_bytes() == b"\xff" * 2048


@pytest.mark.parametrize("key", ["cf", "actuator_lag", "m"])
def test_vehicle_file_must_match_the_table(image: Path, tmp_path: Path, key: str):
    assert write(image, TABLE, "--vehicle", str(VEHICLE)).returncode == 0
    before = image.read_bytes()
    other = vehicle_variant(VEHICLE, key, tmp_path / "other.toml")
    r = write(image, TABLE, "--vehicle", str(other))
    assert r.returncode == 2
    assert "refusing" in r.stderr and f"was not solved for {other}: {key}" in r.stderr
    assert image.read_bytes() == before
    v = run_flash("verify", image, "--vehicle", other)
    assert v.returncode == 2 and "verify failed" in v.stderr
    assert run_flash("verify", image, TABLE, "--vehicle", VEHICLE).returncode == 0


def test_usage_errors_exit_1(image: Path):
    assert run_flash().returncode == 1
    assert run_flash("write", image).returncode == 1
    assert run_flash("erase", image).returncode == 1
    r = run_flash("write", image, TABLE, "--image-kib", "zero")
    assert r.returncode == 1 and "--image-kib" in r.stderr
