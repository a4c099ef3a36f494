"""The Python trajectory shm writer and reader: layout (checked against the offsets written in
platform/linux/shm/traj_shm.h, parsed here by hand), round trip, and the seqlock under a writer
process that rewrites the object as fast as it can."""

import os
import struct
import subprocess
import sys
import textwrap
import time

import numpy as np
import pytest

from latctl import paths, traj_shm


@pytest.fixture
def shm_name():
    name = f"/latctl_test_{os.getpid()}_{time.monotonic_ns()}"
    yield name
    traj_shm.unlink(name)


def test_round_trip_and_layout(shm_name):
    p = paths.iso_double_lane_change(0.5).moved(512345.6784, -1234567.8915, 0.4)
    mp = p.as_array()
    with traj_shm.TrajShmWriter(shm_name, capacity=300) as w:
        seq = w.publish(mp, publish_time_ns=123456789)
        assert seq == 2
        assert w.publish(mp, publish_time_ns=123456790) == 4
    raw = open(traj_shm.shm_path(shm_name), "rb").read()
    assert len(raw) == 64 + 16 * 300
    # the header, at the offsets the C header documents
    assert raw[0:4] == b"LTRJ"
    assert struct.unpack_from("<HHI", raw, 4) == (1, 64, 300)
    assert struct.unpack_from("<Q", raw, 16)[0] == 4
    assert struct.unpack_from("<I", raw, 24)[0] == len(p)
    assert struct.unpack_from("<q", raw, 32)[0] == 123456790
    # origin: the first point rounded to the nearest mm
    assert struct.unpack_from("<ii", raw, 40) == (512345678, -1234567892)
    assert raw[12:16] == raw[28:32] == bytes(4) and raw[48:64] == bytes(16)
    pts = np.frombuffer(raw, dtype="<f4", count=4 * len(p), offset=64).reshape(-1, 4)
    np.testing.assert_array_equal(pts[:, 0], np.float32(mp[:, 0] - 512345.678))
    np.testing.assert_array_equal(pts[:, 3], np.float32(mp[:, 3]))

    with traj_shm.TrajShmReader(shm_name) as r:
        s = r.snapshot()
    assert (s.seq, s.count, s.publish_time_ns) == (4, len(p), 123456790)
    np.testing.assert_array_equal(s.points, pts)
    # back in the map frame: float32 of a local coordinate of ≤ 130 m is within 4 µm
    np.testing.assert_allclose(s.map_points(), mp, rtol=0, atol=4e-6)


def test_errors_are_reported(shm_name):
    with pytest.raises(traj_shm.TrajShmError, match="No such file"):
        traj_shm.TrajShmReader(shm_name)
    with open(traj_shm.shm_path(shm_name), "wb") as f:
        f.write(b"NOPE" + bytes(200))
    with pytest.raises(traj_shm.TrajShmError, match="not a v1 trajectory"):
        traj_shm.TrajShmWriter(shm_name)
    traj_shm.unlink(shm_name)
    with traj_shm.TrajShmWriter(shm_name, capacity=4) as w:
        with pytest.raises(traj_shm.TrajShmError):
            w.publish(np.zeros((5, 4)))
    with pytest.raises(traj_shm.TrajShmError, match="bad shm name"):
        traj_shm.shm_path("/a/b")


def test_writer_grows_and_reader_follows(shm_name):
    with traj_shm.TrajShmWriter(shm_name, capacity=4) as w:
        w.publish(paths.straight(1.5, 0.5).as_array())
    with traj_shm.TrajShmReader(shm_name) as r:
        assert r.snapshot().count == 4 and r.capacity == 4
        with traj_shm.TrajShmWriter(shm_name, capacity=10) as w:
            assert w.capacity == 10
            w.publish(paths.straight(3.5, 0.5).as_array())
        s = r.snapshot()
        assert (s.count, r.capacity, s.seq) == (8, 10, 6)  # publish, grow, publish
        np.testing.assert_allclose(s.points[:, 0], np.arange(8) * 0.5)
    with traj_shm.TrajShmWriter(shm_name, capacity=6) as w:
        assert w.capacity == 10  # never shrunk


def test_touch_refreshes_time_and_keeps_points(shm_name):
    mp = paths.circle(20.0).as_array()
    with traj_shm.TrajShmWriter(shm_name) as w, traj_shm.TrajShmReader(shm_name) as r:
        w.publish(mp, publish_time_ns=5)
        first = r.snapshot()
        w.touch()
        second = r.snapshot()
    assert second.seq == first.seq + 2 and second.publish_time_ns > first.publish_time_ns
    np.testing.assert_array_equal(second.points, first.points)


# Writer process: generation g writes count = 100 + g % 900 points, every float equal to g
# (exact in float32 below 2^24) and origin (g, −g): a copy mixing two generations shows it.
WRITER = textwrap.dedent("""
    import sys, numpy as np
    from latctl import traj_shm
    w = traj_shm.TrajShmWriter(sys.argv[1], capacity=1000)
    g = 1
    sys.stdout.write("ready\\n"); sys.stdout.flush()
    while True:
        n = 100 + g % 900
        w.publish_local(g, -g, np.full((n, 4), g, dtype=np.float32), publish_time_ns=g)
        g += 1
""")


def consistent(count: int, t: int, ox: int, oy: int, pts: np.ndarray) -> bool:
    g = t
    return (count == 100 + g % 900 and ox == g and oy == -g and len(pts) == count
            and bool(np.all(pts == np.float32(g))))


def test_reader_never_accepts_a_torn_write(shm_name):
    with traj_shm.TrajShmWriter(shm_name, capacity=1000) as w:
        w.publish_local(0, 0, np.zeros((100, 4), np.float32), publish_time_ns=0)
    proc = subprocess.Popen([sys.executable, "-c", WRITER, shm_name], stdout=subprocess.PIPE)
    try:
        assert proc.stdout.readline() == b"ready\n"
        reads, accepted, rejected, torn_naive = 100_000, 0, 0, 0
        generations = set()
        with traj_shm.TrajShmReader(shm_name) as r:
            mm = r._m.mm
            for i in range(reads):
                s = r.try_snapshot()
                if s is None:
                    rejected += 1
                else:
                    accepted += 1
                    assert consistent(s.count, s.publish_time_ns, s.origin_x_mm,
                                      s.origin_y_mm, s.points), f"torn snapshot accepted: {s}"
                    generations.add(s.publish_time_ns)
                if i % 10 == 0:
                    # control: the same copy without the seqlock does see torn content, so
                    # the check above is able to fail
                    count, _, t, ox, oy = struct.unpack_from("<IIqii", mm, 24)
                    pts = np.frombuffer(mm[64:64 + 16 * min(count, 1000)], "<f4").reshape(-1, 4)
                    torn_naive += not consistent(count, t, ox, oy, pts)
        assert proc.poll() is None, "writer died"
    finally:
        proc.kill()
        proc.wait()
    print(f"reads {reads}: accepted {accepted} ({len(generations)} generations), "
          f"rejected {rejected}; naive copies torn: {torn_naive}")
    # progress (the machine may have fewer free cores than processes: keep the bar low)
    assert accepted >= 1000 and len(generations) >= 10
    assert rejected > 0 and torn_naive > 0  # the writer really raced the reader
