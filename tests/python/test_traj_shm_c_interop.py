"""The C trajectory shm reader/writer (platform/linux/shm/, via build/tests/traj_shm_cli) and the
Python ones (latctl.traj_shm) speak the same object: each reads what the other writes, bit for
bit, and the C reader rejects bad content a Python writer offers with the status naming it."""

import os
import subprocess
import time
from pathlib import Path

import numpy as np
import pytest

from latctl import paths, traj_shm

CLI = Path(__file__).resolve().parents[2] / "build" / "tests" / "traj_shm_cli"


@pytest.fixture
def shm_name():
    name = f"/latctl_test_interop_{os.getpid()}_{time.monotonic_ns()}"
    yield name
    traj_shm.unlink(name)


def c_read(name: str) -> tuple[dict[str, str], np.ndarray]:
    assert CLI.exists(), f"{CLI} is missing: run `make` first"
    out = subprocess.run([str(CLI), "read", name], capture_output=True, text=True, check=True,
                         timeout=30).stdout.splitlines()
    head = dict(field.split("=", 1) for field in out[0].split())
    pts = np.array([[float(v) for v in line.split()] for line in out[1:]], dtype=np.float32)
    return head, pts.reshape(-1, 4)


def test_python_writes_c_reads(shm_name):
    mp = paths.iso_double_lane_change(0.5).moved(512345.6784, -1234567.8915, 0.4).as_array()
    with traj_shm.TrajShmWriter(shm_name, capacity=len(mp) + 7) as w:
        seq = w.publish(mp, publish_time_ns=987654321)
    with traj_shm.TrajShmReader(shm_name) as r:
        py = r.snapshot()
    head, pts = c_read(shm_name)
    assert head["status"] == "OK"
    assert (int(head["seq"]), int(head["count"]), int(head["capacity"]), int(head["time"])) == \
        (seq, len(mp), len(mp) + 7, 987654321)
    assert (int(head["ox"]), int(head["oy"])) == (py.origin_x_mm, py.origin_y_mm)
    np.testing.assert_array_equal(pts, py.points)


def test_c_writes_python_reads(shm_name):
    rng = np.random.default_rng(5)
    local = np.column_stack([np.cumsum(rng.uniform(0.1, 2.0, 50)), rng.uniform(-5, 5, 50),
                             rng.uniform(-3, 3, 50), rng.uniform(-0.2, 0.2, 50)]).astype(np.float32)
    text = "".join(" ".join(repr(float(v)) for v in row) + "\n" for row in local)
    out = subprocess.run([str(CLI), "write", shm_name, "64", "-123456", "7890", "42"],
                         input=text, capture_output=True, text=True, check=True, timeout=30)
    assert out.stdout.strip() == "status=OK"
    with traj_shm.TrajShmReader(shm_name) as r:
        s = r.snapshot()
    assert (s.seq, s.count, s.publish_time_ns, s.origin_x_mm, s.origin_y_mm) == \
        (2, 50, 42, -123456, 7890)
    np.testing.assert_array_equal(s.points, local)


@pytest.mark.parametrize("corrupt, status", [
    (lambda p: p.__setitem__((4, 0), np.nan), "NONFINITE"),
    (lambda p: p.__setitem__((4, 3), np.inf), "NONFINITE"),
    (lambda p: p.__setitem__(5, p[4]), "ZERO_SEGMENT"),
    (lambda p: p.__setitem__((6, 3), -2.0), "BAD_KAPPA"),
])
def test_c_reader_rejects_bad_python_content(shm_name, corrupt, status):
    pts = np.column_stack([np.arange(10.0), np.zeros(10), np.zeros(10), np.zeros(10)])
    corrupt(pts)
    with traj_shm.TrajShmWriter(shm_name, capacity=16) as w:
        w.publish_local(0, 0, pts.astype(np.float32), publish_time_ns=1)
    head, _ = c_read(shm_name)
    assert head["status"] == status


def test_c_reader_rejects_a_single_point_and_reports_empty_and_missing(shm_name):
    head, _ = c_read(shm_name)
    assert head["status"] == "NO_OBJECT"
    with traj_shm.TrajShmWriter(shm_name, capacity=16) as w:
        head, _ = c_read(shm_name)
        assert head["status"] == "EMPTY"
        w.publish_local(0, 0, np.zeros((1, 4), dtype=np.float32), publish_time_ns=1)
        head, _ = c_read(shm_name)
        assert head["status"] == "BAD_COUNT"
