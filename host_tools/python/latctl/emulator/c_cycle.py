"""latctld's own cycle in-process: build/lib/liblatctl_sim.so (host_tools/sim/latctl_sim.h)
behind a python-can bus, so the emulator talks to it exactly as to latctld on vcan.

`SimBus` is a `can.BusABC`: every frame the emulator sends goes into the C cycle
(frame_rx_handle, as latctld --trigger frame receives it); a POSE_HEADING runs cycle_run, and
that cycle's STEERING_CMD and LATCTL_STATUS come back from `recv`. Hand it to
`VehicleBus(bus=SimBus(...))` and drive with `CanController`: frames are packed and checked by
cantools from the DBC on the harness side, counters and CRCs included, as over the real bus.
Nothing runs in another thread: `recv` on an empty queue waits out its timeout (nothing can
arrive meanwhile) and returns None.
"""
from __future__ import annotations

import ctypes
import time
from pathlib import Path

import can
import numpy as np

from ..traj_shm import to_local
from .canio import repo_root

LIB_PATH = repo_root() / "build" / "lib" / "liblatctl_sim.so"
DEFAULT_HOLD_MS = 500  # latctld's --engage-hold-ms default


class SimError(RuntimeError):
    """The C side refused its vehicle file, table or trajectory (the message says why)."""


class _Frame(ctypes.Structure):
    _fields_ = [("can_id", ctypes.c_uint32), ("len", ctypes.c_uint8),
                ("data", ctypes.c_uint8 * 8)]


class _Output(ctypes.Structure):
    _fields_ = [("steering", _Frame), ("status", _Frame), ("state", ctypes.c_uint32),
                ("faults", ctypes.c_uint32), ("core_ran", ctypes.c_uint32),
                ("flags", ctypes.c_uint32), ("delta_rad", ctypes.c_float),
                ("delta_ff_rad", ctypes.c_float), ("e_d_m", ctypes.c_float),
                ("e_phi_rad", ctypes.c_float), ("engage_status", _Frame)]


_lib: ctypes.CDLL | None = None


def library(path: Path = LIB_PATH) -> ctypes.CDLL:
    """The loaded liblatctl_sim.so (once per process), with its prototypes declared."""
    global _lib
    if _lib is None:
        if not path.exists():
            raise SimError(f"{path}: not built (make {path.relative_to(repo_root())})")
        lib = ctypes.CDLL(str(path))
        lib.latctl_sim_create.restype = ctypes.c_void_p
        lib.latctl_sim_create.argtypes = [ctypes.c_char_p, ctypes.c_char_p, ctypes.c_uint32,
                                          ctypes.c_uint32, ctypes.c_char_p, ctypes.c_size_t]
        lib.latctl_sim_set_trajectory.restype = ctypes.c_bool
        lib.latctl_sim_set_trajectory.argtypes = [ctypes.c_void_p, ctypes.c_int32,
                                                  ctypes.c_int32, ctypes.c_void_p,
                                                  ctypes.c_uint32, ctypes.c_char_p,
                                                  ctypes.c_size_t]
        lib.latctl_sim_frame.restype = ctypes.c_bool
        lib.latctl_sim_frame.argtypes = [ctypes.c_void_p, ctypes.c_uint32, ctypes.c_char_p,
                                         ctypes.c_size_t, ctypes.POINTER(_Output)]
        lib.latctl_sim_destroy.restype = None
        lib.latctl_sim_destroy.argtypes = [ctypes.c_void_p]
        _lib = lib
    return _lib


def _message(f: _Frame) -> can.Message:
    return can.Message(arbitration_id=f.can_id, data=bytes(f.data[:f.len]), is_extended_id=False)


class SimBus(can.BusABC):
    """The vehicle's view of a bus with latctld on it, latctld being the C cycle in-process.

    vehicle, table: latctld's --vehicle and --table (files); map_points: (N, 4) float64 map x,
    y, θ, κ — published as the trajectory shm would hold them (local float32 around the first
    point rounded to the mm). `cycles` records, per cycle run, the core's figures
    (state, faults, core_ran, flags, δ, δ_ff, e_d, e_φ)."""

    def __init__(self, vehicle: Path, table: Path, map_points: np.ndarray, rate_hz: int = 100,
                 engage_hold_ms: int = DEFAULT_HOLD_MS, **kwargs: object) -> None:
        self._lib = library()
        err = ctypes.create_string_buffer(512)
        handle = self._lib.latctl_sim_create(str(vehicle).encode(), str(table).encode(),
                                             rate_hz, engage_hold_ms, err, len(err))
        if not handle:
            raise SimError(err.value.decode(errors="replace"))
        self._sim = ctypes.c_void_p(handle)
        mp = np.asarray(map_points, dtype=float)
        ox, oy, local = to_local(mp[:, :2])
        pts = np.ascontiguousarray(np.column_stack([local, mp[:, 2:4].astype(np.float32)]),
                                   dtype=np.float32)
        if not self._lib.latctl_sim_set_trajectory(self._sim, ox, oy, pts.ctypes.data,
                                                   len(pts), err, len(err)):
            self._lib.latctl_sim_destroy(self._sim)
            raise SimError(err.value.decode(errors="replace"))
        self._out = _Output()
        self._queue: list[can.Message] = []
        self.cycles: list[tuple[float, ...]] = []
        self.channel_info = f"latctl_sim {vehicle} {table}"
        super().__init__(channel="latctl_sim", **kwargs)  # type: ignore[arg-type]

    def send(self, msg: can.Message, timeout: float | None = None) -> None:
        data = bytes(msg.data)
        if self._lib.latctl_sim_frame(self._sim, msg.arbitration_id, data, len(data),
                                      ctypes.byref(self._out)):
            o = self._out
            self._queue += [_message(o.steering), _message(o.status),
                            _message(o.engage_status)]
            self.cycles.append((o.state, o.faults, o.core_ran, o.flags, o.delta_rad,
                                o.delta_ff_rad, o.e_d_m, o.e_phi_rad))

    def _recv_internal(self, timeout: float | None) -> tuple[can.Message | None, bool]:
        if self._queue:
            return self._queue.pop(0), False
        if timeout:
            time.sleep(timeout)  # single-threaded: nothing can arrive while we wait
        return None, False

    @property
    def delta_ff(self) -> np.ndarray:
        """δ_ff of every cycle run (NaN where the core did not run), like latctld's telemetry."""
        return np.array([c[5] if c[2] else np.nan for c in self.cycles], dtype=float)

    def shutdown(self) -> None:
        if getattr(self, "_sim", None) is not None:
            self._lib.latctl_sim_destroy(self._sim)
            self._sim = None
        super().shutdown()
