"""latctl-flash on a real MTD partition: mtdram (1 MiB, 64 KiB erase blocks, like NOR).

Run inside the vcan VM, which loads mtdram and gives /dev/mtd0 (`make test-hil-flash`):
    build/bin/vcan-run --mtdram 1024:64 -- .venv/bin/pytest -q tests/hil/test_flash_mtd.py
What is on the flash is read back with Debian's mtd-utils (`mtd_debug read`; inside the kill
loop, where every process start costs seconds in the VM, straight from /dev/mtd0, a read path
the first write test checks against mtd_debug) and the slots are decoded independently
(tests/unit/flash/slot_image.py); the device is erased with mtd-utils' `flash_erase` before
each test.
"""
from __future__ import annotations

import functools
import os
import random
import re
import shutil
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(REPO / "tests" / "unit" / "flash"))
from slot_image import (LATCTL_FLASH, active_slot, info_active, read_slots, run_flash,  # noqa: E402
                        vehicle_variant)

MTD = Path("/dev/mtd0")
TABLE = REPO / "tables" / "sedan.bin"
VARIANT = REPO / "build" / "tests" / "flash" / "variant.bin"
VEHICLE = REPO / "tables" / "sedan.toml"
N_KILLS = 24
SEED = int(os.environ.get("LATCTL_TEST_SEED", time.time_ns() % 2**32))


def mtd_tool(name: str) -> str:
    path = shutil.which(name) or shutil.which(name, path="/usr/sbin:/sbin")
    assert path, f"{name} not found: install Debian's mtd-utils (host_tools/debian-packages.txt)"
    return path


@functools.lru_cache(maxsize=1)
def mtd_info() -> dict[str, int]:
    out = subprocess.run([mtd_tool("mtd_debug"), "info", str(MTD)], capture_output=True,
                         text=True, check=True).stdout
    return {k: int(v) for k, v in re.findall(r"mtd\.(size|erasesize|writesize) = (\d+)", out)}


def dump(tmp_path: Path) -> bytes:
    """The whole partition as mtd_debug reads it."""
    out = tmp_path / "dump.bin"
    size = mtd_info()["size"]
    subprocess.run([mtd_tool("mtd_debug"), "read", str(MTD), "0", str(size), str(out)],
                   capture_output=True, check=True)
    data = out.read_bytes()
    assert len(data) == size
    return data


def read_mtd() -> bytes:
    """The whole partition read straight from the character device (no process to start: the
    VM is slow to spawn; mtd_debug does the cross-checks outside the kill loop)."""
    with open(MTD, "rb", buffering=0) as f:
        return f.read()


@pytest.fixture(autouse=True)
def erased_mtd():
    assert MTD.exists(), "no /dev/mtd0: run inside build/bin/vcan-run --mtdram 1024:64 -- ..."
    subprocess.run([mtd_tool("flash_erase"), "-q", str(MTD), "0", "0"], check=True)


@pytest.fixture(scope="module")
def erase_bytes() -> int:
    return mtd_info()["erasesize"]


def flip_one_bit(offset: int) -> int:
    """Clear one set bit of the first non-zero byte at or after `offset`, as a stray NOR
    program would; returns the offset of that byte."""
    with open(MTD, "r+b", buffering=0) as f:
        f.seek(offset)
        data = f.read(4096)
        i = next(i for i, b in enumerate(data) if b != 0)
        f.seek(offset + i)
        f.write(bytes([data[i] & (data[i] - 1)]))
    return offset + i


def test_geometry_matches_mtd_debug(erase_bytes: int):
    info = mtd_info()
    assert (info["size"], erase_bytes) == (1024 * 1024, 64 * 1024)
    r = run_flash("info", MTD)
    assert f"mtd, {info['size']} bytes, erase {erase_bytes}, write {info['writesize']}" in r.stdout
    assert "slot bytes: 524288" in r.stdout
    assert r.returncode == 3 and "active: none" in r.stdout  # freshly erased


def test_write_verify_and_cross_check_with_mtd_debug(tmp_path: Path, erase_bytes: int, capsys):
    table, variant = TABLE.read_bytes(), VARIANT.read_bytes()
    ts = time.perf_counter()
    assert run_flash("--help").returncode == 0  # the cost of starting the process alone
    t0 = time.perf_counter()
    w = run_flash("write", MTD, TABLE, "--vehicle", VEHICLE)
    t1 = time.perf_counter()
    assert w.returncode == 0, w.stderr
    v = run_flash("verify", MTD, TABLE, "--vehicle", VEHICLE)
    t2 = time.perf_counter()
    assert v.returncode == 0 and "identical" in v.stdout, v.stderr
    image = dump(tmp_path)
    assert read_mtd() == image
    a, b = read_slots(image, erase_bytes)
    assert a.valid and a.sequence == 1 and a.payload == table
    assert not b.valid
    used = 32 + len(table)
    assert set(image[used:]) == {0xFF}  # nothing but slot A's header + payload programmed

    assert run_flash("write", MTD, VARIANT).returncode == 0
    image2 = dump(tmp_path)
    assert image2[:len(image) // 2] == image[:len(image) // 2]  # slot A untouched
    act = active_slot(image2, erase_bytes)
    assert (act.name, act.sequence, act.payload) == ("B", 2, variant)
    assert info_active(MTD) == ("B", 2)
    # the dump, as an image file, reads the same through latctl-flash
    (tmp_path / "dump.img").write_bytes(image2)
    assert info_active(tmp_path / "dump.img") == ("B", 2)
    in_process = re.search(r"read back: ([0-9.]+) ms", w.stdout)
    assert in_process, w.stdout
    with capsys.disabled():
        print(f"\n  mtdram 1 MiB / 64 KiB: write {len(table)} B {in_process.group(1)} ms in "
              f"latctl-flash; wall: write {1e3 * (t1 - t0):.0f} ms, "
              f"verify {1e3 * (t2 - t1):.0f} ms, starting the process alone "
              f"{1e3 * (t0 - ts):.0f} ms")


def kill_write_at(table: Path, target: int) -> int:
    """Start a write that pauses once `target` bytes are programmed (0: right after the erase),
    SIGKILL it there, and return the programmed-byte count it reported."""
    p = subprocess.Popen([str(LATCTL_FLASH), "write", str(MTD), str(table), "--pause-at",
                          str(target)], stdin=subprocess.PIPE, stdout=subprocess.DEVNULL,
                         stderr=subprocess.PIPE, text=True)
    line = p.stderr.readline()
    p.send_signal(signal.SIGKILL)
    assert p.wait(timeout=30) == -signal.SIGKILL
    p.stdin.close()
    p.stderr.close()
    m = re.fullmatch(r"paused: programmed=(\d+)\n", line)
    assert m, f"writer did not pause at {target}: {line!r}"
    return int(m.group(1))


def test_sigkill_during_writes_keeps_the_previous_table(erase_bytes: int, capsys):
    rng = random.Random(SEED)
    tables = [TABLE, VARIANT]
    assert run_flash("write", MTD, TABLE).returncode == 0
    current = 0  # index into tables of the active table
    sequence = 1
    total = 32 + TABLE.stat().st_size
    assert VARIANT.stat().st_size + 32 == total
    targets = [0, 1, total - 33, total - 32, total - 31, total - 16, total - 1]
    targets += [rng.randrange(0, total) for _ in range(N_KILLS - len(targets))]
    mid_write = completed = 0
    for i, target in enumerate(targets):
        nxt = 1 - current
        programmed = kill_write_at(tables[nxt], target)
        assert programmed == target
        image = read_mtd()
        act = active_slot(image, erase_bytes)
        if (act.sequence, act.payload) == (sequence + 1, tables[nxt].read_bytes()):
            # every byte the header needed is on the flash: only when the bytes not yet
            # programmed (the end of the header CRC) were 0xFF anyway
            assert programmed >= total - 4, f"kill {i} at {programmed}/{total}: committed early"
            current, sequence = nxt, sequence + 1
        else:
            assert (act.sequence, act.payload) == (sequence, tables[current].read_bytes()), (
                f"kill {i} at {programmed}/{total} bytes (seed {SEED}): previous table lost")
            mid_write += 1
        assert info_active(MTD) == (act.name, sequence)
        if i % 4 == 3:  # now and then let a write finish, so both slots get interrupted
            assert run_flash("write", MTD, tables[1 - current]).returncode == 0
            current, sequence = 1 - current, sequence + 1
            completed += 1
    assert mid_write >= 20
    assert active_slot(read_mtd(), erase_bytes).sequence == sequence
    with capsys.disabled():
        print(f"\n  {mid_write} SIGKILLs during writes of {total} bytes (seed {SEED}): previous "
              f"table active every time; {completed} completed writes in between")


def test_corrupt_active_slot_falls_back_then_none_valid(tmp_path: Path, erase_bytes: int):
    assert run_flash("write", MTD, TABLE).returncode == 0
    assert run_flash("write", MTD, VARIANT).returncode == 0
    slot_bytes = mtd_info()["size"] // 2
    flip_one_bit(slot_bytes + 32 + 200)  # one byte of B's payload
    assert info_active(MTD) == ("A", 1)
    assert run_flash("verify", MTD, TABLE).returncode == 0
    assert active_slot(dump(tmp_path), erase_bytes).name == "A"
    assert flip_one_bit(8) == 8  # A's sequence number 1 → 0: its header CRC fails
    assert info_active(MTD) is None
    r = run_flash("verify", MTD)
    assert r.returncode == 3 and "no valid slot" in r.stderr
    # a new write recovers: it goes to A (no valid slot) with sequence 1
    assert run_flash("write", MTD, TABLE).returncode == 0
    assert info_active(MTD) == ("A", 1)


def test_refusals_leave_the_partition_untouched(tmp_path: Path):
    assert run_flash("write", MTD, TABLE).returncode == 0
    before = dump(tmp_path)
    broken = bytearray(TABLE.read_bytes())
    broken[-1] ^= 0x80  # the table's own CRC
    (tmp_path / "broken.bin").write_bytes(bytes(broken))
    r = run_flash("write", MTD, tmp_path / "broken.bin")
    assert r.returncode == 2 and "CRC mismatch" in r.stderr
    other = vehicle_variant(VEHICLE, "actuator_lag", tmp_path / "other.toml")
    r = run_flash("write", MTD, TABLE, "--vehicle", other)
    assert r.returncode == 2 and "was not solved for" in r.stderr
    assert dump(tmp_path) == before


def run_lane_change(table: Path, out: Path) -> tuple[list[str], list[list[str]], int]:
    """latctl-scenario's ISO lane change against the real latctld with --table `table`.
    Returns the emulator's CSV and the daemon's trace (minus its clock column) as text, and how
    many more cycles the trace has than the run: the warm-up, which the harness repeats when
    latctld answers its start sample late (so it varies with the machine's load)."""
    r = subprocess.run([str(REPO / ".venv" / "bin" / "latctl-scenario"), "run", "iso-dlc-60",
                        "--table", str(table), "--no-plot", "--out", str(out)],
                       capture_output=True, text=True, timeout=1200)
    assert r.returncode in (0, 1), r.stdout + r.stderr  # 1: ran, the scenario's figures failed
    emulator = (out / "iso-dlc-60.csv").read_text().splitlines()
    trace = [row.split(",")[1:] for row in (out / "iso-dlc-60.trace.csv").read_text().splitlines()]
    assert len(emulator) > 900 and len(trace) > 900
    return emulator, trace, len(trace) - len(emulator)


def test_daemon_on_the_partition_steers_exactly_as_with_the_file_table(tmp_path: Path):
    # A: the default table, B: the variant (every gain × 1.25) with one payload bit flipped, so
    # the daemon must fall back from the newer slot B to A
    assert run_flash("write", MTD, TABLE).returncode == 0
    assert run_flash("write", MTD, VARIANT).returncode == 0
    slot_bytes = mtd_info()["size"] // 2
    flip_one_bit(slot_bytes + 32 + 300)
    assert info_active(MTD) == ("A", 1)
    file_csv, file_trace, file_warmup = run_lane_change(TABLE, tmp_path / "file")
    k = file_trace[0].index("k1")
    assert any(float(row[k]) != 0.0 for row in file_trace[1:])  # gains were looked up
    # Lock-step runs repeat exactly when their warm-ups took as many cycles: run again (at most
    # twice) when the harness's warm-up differed, then demand identity.
    for attempt in range(3):
        mtd_csv, mtd_trace, mtd_warmup = run_lane_change(MTD, tmp_path / f"mtd{attempt}")
        if mtd_warmup == file_warmup:
            break
    assert mtd_warmup == file_warmup, "warm-ups never took the same number of cycles"
    assert mtd_trace == file_trace  # same gains, errors, δ, state and faults every cycle
    assert mtd_csv == file_csv      # hence the same steering and the same vehicle path


def test_daemon_refuses_a_partition_without_a_valid_slot():
    assert run_flash("write", MTD, TABLE).returncode == 0
    flip_one_bit(32 + 100)  # A's payload; B is erased
    r = subprocess.run([str(REPO / "build" / "bin" / "latctld"), "--table", str(MTD),
                        "--vehicle", str(VEHICLE), "--can", "vcan0", "--no-rt"],
                       capture_output=True, text=True, timeout=60)
    assert r.returncode == 2  # bad gain table: never started, never sent ACTIVE=1
    assert str(MTD) in r.stderr and "no valid slot" in r.stderr, r.stderr
