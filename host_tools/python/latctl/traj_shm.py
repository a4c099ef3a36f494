"""Python writer and reader of the trajectory shared memory (layout: platform/linux/shm/traj_shm.h).

The object is the file /dev/shm/NAME (what shm_open("/NAME") opens), memory-mapped. The
sequence counter is a seqlock: the writer makes it odd, writes the content, makes it even; a
reader copies the content between two reads of it and keeps the copy only when both reads are
equal and even.

Memory ordering: seq is loaded and stored as one aligned 8-byte access (a memoryview cast to
native uint64, which CPython reads and writes with one fixed-size memcpy: one instruction), and the
content is copied with memcpy between those accesses. On x86-64 (total store order, no load
reordering with older loads) that is the fence the protocol asks for; CPython executes the
accesses in program order. On weakly ordered CPUs (ARM) this module is not a safe seqlock
writer — use the C writer there.

Map-frame points become local ones by the project's rule: the origin is the first point rounded
to the nearest millimetre, and each point is stored as float32 of (x − origin).
"""

from __future__ import annotations

import mmap
import os
import struct
import time
from dataclasses import dataclass

import numpy as np

from .shm_name import TrajShmError, shm_path, unlink  # noqa: F401 (this module's API too)

MAGIC = b"LTRJ"
VERSION = 1
HEADER_BYTES = 64
POINT_BYTES = 16
DEFAULT_NAME = "/latctl_traj"
DEFAULT_CAPACITY = 4096

_OFF_SEQ = 16
_IDENT = struct.Struct("<4sHHII")  # magic, version, header_bytes, capacity, reserved0
_BODY = struct.Struct("<IIqii")    # count, reserved1, publish_time_ns, origin_x_mm, origin_y_mm
_OFF_BODY = 24


def to_local(xy_map: np.ndarray) -> tuple[int, int, np.ndarray]:
    """(origin_x_mm, origin_y_mm, (N,2) float32 local x, y) from (N,2) float64 map x, y."""
    ox = int(round(float(xy_map[0, 0]) * 1000.0))
    oy = int(round(float(xy_map[0, 1]) * 1000.0))
    local = np.empty((len(xy_map), 2), dtype=np.float32)
    local[:, 0] = xy_map[:, 0] - ox / 1000.0
    local[:, 1] = xy_map[:, 1] - oy / 1000.0
    return ox, oy, local


@dataclass(frozen=True)
class Snapshot:
    """A consistent copy of the object's content."""

    seq: int
    count: int
    publish_time_ns: int
    origin_x_mm: int
    origin_y_mm: int
    points: np.ndarray  # (count, 4) float32 local x, y, theta, kappa

    def map_points(self) -> np.ndarray:
        """(count, 4) float64 with x, y back in the map frame."""
        out = self.points.astype(float)
        out[:, 0] += self.origin_x_mm / 1000.0
        out[:, 1] += self.origin_y_mm / 1000.0
        return out


class _Mapping:
    def __init__(self, name: str, writable: bool, capacity: int | None = None) -> None:
        self.path = shm_path(name)
        flags = os.O_RDWR | os.O_CREAT if writable else os.O_RDONLY
        try:
            fd = os.open(self.path, flags, 0o644)
        except OSError as e:
            raise TrajShmError(f"{self.path}: {e.strerror}") from e
        try:
            size = os.fstat(fd).st_size
            if writable and size == 0:
                cap = capacity or DEFAULT_CAPACITY
                os.ftruncate(fd, HEADER_BYTES + POINT_BYTES * cap)
                size = HEADER_BYTES + POINT_BYTES * cap
                fresh = True
            else:
                fresh = False
            if size < HEADER_BYTES:
                raise TrajShmError(f"{self.path}: {size} bytes is smaller than the header")
            prot = mmap.PROT_READ | (mmap.PROT_WRITE if writable else 0)
            self.mm = mmap.mmap(fd, size, mmap.MAP_SHARED, prot)
        finally:
            os.close(fd)
        self.size = size
        # seq is one aligned 8-byte word: each load and store of it is a single access
        self._words = memoryview(self.mm)[:HEADER_BYTES].cast("Q")
        if fresh:
            _IDENT.pack_into(self.mm, 0, MAGIC, VERSION, HEADER_BYTES,
                             (size - HEADER_BYTES) // POINT_BYTES, 0)
        magic, version, header_bytes, cap, _ = _IDENT.unpack_from(self.mm, 0)
        if magic != MAGIC or version != VERSION or header_bytes != HEADER_BYTES:
            self.close()
            raise TrajShmError(f"{self.path}: not a v{VERSION} trajectory object "
                               f"(magic {magic!r}, version {version}, header {header_bytes})")
        if HEADER_BYTES + POINT_BYTES * cap > size:
            self.close()
            raise TrajShmError(f"{self.path}: capacity {cap} does not fit in {size} bytes")
        self.capacity = cap

    def load_seq(self) -> int:
        return int(self._words[_OFF_SEQ // 8])

    def store_seq(self, value: int) -> None:
        self._words[_OFF_SEQ // 8] = value

    def close(self) -> None:
        self._words.release()
        self.mm.close()


class _Closable:
    """`with` support for the writer and the reader."""

    def close(self) -> None:
        raise NotImplementedError

    def __enter__(self):
        return self

    def __exit__(self, *exc) -> None:
        self.close()


class TrajShmWriter(_Closable):
    """Creates (if needed) and updates the object. One writer at a time."""

    def __init__(self, name: str = DEFAULT_NAME, capacity: int | None = None) -> None:
        """Open `name`, creating it with room for `capacity` points (default DEFAULT_CAPACITY)
        or growing an existing, smaller one (never shrinking it: a reader mapping past the end
        of a shrunk object would fault). Refuses an object that is not a v1 trajectory."""
        self._name = name
        self._m = _Mapping(name, writable=True, capacity=capacity)
        if capacity is not None and capacity > self._m.capacity:
            self._grow(capacity)
        self.capacity = self._m.capacity

    def _grow(self, capacity: int) -> None:
        fd = os.open(self._m.path, os.O_RDWR)
        try:
            os.ftruncate(fd, HEADER_BYTES + POINT_BYTES * capacity)  # larger before announced
        finally:
            os.close(fd)
        self._m.close()
        self._m = _Mapping(self._name, writable=True)
        # a capacity change is an update like any other: readers see it whole, then remap
        busy = self._begin()
        struct.pack_into("<I", self._m.mm, 8, capacity)
        self._m.store_seq(busy + 1)
        self._m.capacity = capacity

    def _begin(self) -> int:
        """Make seq odd (readers back off) and return it. seq only grows, so a reader never
        sees an old value again; an odd seq left by a writer that died mid-update is stepped
        over, not reused."""
        seq = self._m.load_seq()
        busy = seq + 1 if seq % 2 == 0 else seq + 2
        self._m.store_seq(busy)
        return busy

    def publish_local(self, origin_x_mm: int, origin_y_mm: int, points: np.ndarray,
                      publish_time_ns: int | None = None) -> int:
        """Write (N,4) local float32 points; returns the new (even) seq. No content checks:
        the reader's job is to reject bad content, and tests use this to offer it some."""
        pts = np.ascontiguousarray(points, dtype="<f4")
        n = len(pts)
        if pts.ndim != 2 or pts.shape[1] != 4 or n > self.capacity:
            raise TrajShmError(f"need (N≤{self.capacity}, 4) points, got {pts.shape}")
        t = time.clock_gettime_ns(time.CLOCK_MONOTONIC) if publish_time_ns is None \
            else publish_time_ns
        busy = self._begin()
        _BODY.pack_into(self._m.mm, _OFF_BODY, n, 0, t, origin_x_mm, origin_y_mm)
        self._m.mm[HEADER_BYTES:HEADER_BYTES + POINT_BYTES * n] = pts.tobytes()
        self._m.store_seq(busy + 1)  # even: stable
        return busy + 1

    def publish(self, map_points: np.ndarray, publish_time_ns: int | None = None) -> int:
        """Write (N,4) map-frame x, y, theta, kappa (float64): origin by the mm rounding rule."""
        mp = np.asarray(map_points, dtype=float)
        ox, oy, local = to_local(mp[:, :2])
        pts = np.column_stack([local, mp[:, 2:4].astype(np.float32)])
        return self.publish_local(ox, oy, pts, publish_time_ns)

    def touch(self) -> int:
        """Republish the same content with a new publish time (a planner's heartbeat)."""
        count, _, _, ox, oy = _BODY.unpack_from(self._m.mm, _OFF_BODY)
        n = min(count, self.capacity)
        raw = bytes(self._m.mm[HEADER_BYTES:HEADER_BYTES + POINT_BYTES * n])
        return self.publish_local(ox, oy, np.frombuffer(raw, dtype="<f4").reshape(n, 4))

    def close(self) -> None:
        self._m.close()


class TrajShmReader(_Closable):
    """Maps the object read-only and takes consistent snapshots of it."""

    def __init__(self, name: str = DEFAULT_NAME) -> None:
        self._name = name
        self._m = _Mapping(name, writable=False)
        self.capacity = self._m.capacity

    def seq(self) -> int:
        return self._m.load_seq()

    def try_snapshot(self) -> Snapshot | None:
        """One attempt: a consistent copy, or None if a write was in progress or overlapped."""
        s1 = self._m.load_seq()
        if s1 % 2:
            return None
        if struct.unpack_from("<I", self._m.mm, 8)[0] > self.capacity:
            # the writer grew the object: map its new size, the caller retries
            self._m.close()
            self._m = _Mapping(self._name, writable=False)
            self.capacity = self._m.capacity
            return None
        mm = self._m.mm
        count, _, t, ox, oy = _BODY.unpack_from(mm, _OFF_BODY)
        n = min(count, self.capacity)
        raw = mm[HEADER_BYTES:HEADER_BYTES + POINT_BYTES * n]
        s2 = self._m.load_seq()
        if s1 != s2:
            return None
        pts = np.frombuffer(raw, dtype="<f4").reshape(n, 4)
        return Snapshot(s1, count, t, ox, oy, pts)

    def snapshot(self, timeout_s: float = 1.0) -> Snapshot:
        """Retry try_snapshot until it succeeds; TrajShmError after timeout_s."""
        deadline = time.monotonic() + timeout_s
        while True:
            snap = self.try_snapshot()
            if snap is not None:
                return snap
            if time.monotonic() > deadline:
                raise TrajShmError(f"{self._m.path}: no consistent snapshot in {timeout_s} s")
            time.sleep(0)

    def close(self) -> None:
        self._m.close()

