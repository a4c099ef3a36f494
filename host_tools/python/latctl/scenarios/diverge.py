"""When a run has gone wrong beyond measuring: the car is more than 5 m off its path, or a signal
it would report is outside its DBC range (it could not even be sent). The drive loop asks a
`DivergenceWatch` before every sample and stops the run with its sentence, which the result
keeps as a failure ("diverged: ..."): a spinning car is a failed run, never a traceback.
"""
from __future__ import annotations

import math

import numpy as np

from ..emulator.canio import FrameCodec
from ..emulator.plant import Plant
from ..emulator.sensors import Measurement
from ..paths import Path2D

E_D_LIMIT_M = 5.0
SEARCH_WINDOW = 200  # points either side of the last match (the car moves < 1 m per cycle)


def reported_signals(m: Measurement) -> dict[str, float]:
    """The DBC signal each measured quantity travels in (canio.VehicleBus.send_sample)."""
    return {"VX": m.vx_m_s, "VY": m.vy_m_s, "YAW_RATE": m.yaw_rate_rad_s, "X": m.x_m,
            "Y": m.y_m, "HEADING": m.heading_rad}


class DivergenceWatch:
    """A `drive.Watch` for one path: distance from the CoG to the path polyline (a window
    search around the last match, a full one first) and the DBC ranges of the input signals."""

    def __init__(self, path: Path2D, codec: FrameCodec, e_d_limit_m: float = E_D_LIMIT_M) -> None:
        self.x, self.y = np.asarray(path.x, float), np.asarray(path.y, float)
        self.e_d_limit_m = e_d_limit_m
        self.ranges: dict[str, tuple[float, float]] = {}
        for msg in codec.db.messages:
            for sig in msg.signals:
                if sig.minimum is not None and sig.maximum is not None:
                    self.ranges.setdefault(sig.name, (float(sig.minimum), float(sig.maximum)))
        self._index: int | None = None

    def distance_m(self, x: float, y: float) -> float:
        """Distance to the path polyline (the two segments around the nearest point)."""
        n = len(self.x)
        lo, hi = (0, n) if self._index is None else (max(0, self._index - SEARCH_WINDOW),
                                                      min(n, self._index + SEARCH_WINDOW))
        i = lo + int(np.argmin((self.x[lo:hi] - x) ** 2 + (self.y[lo:hi] - y) ** 2))
        self._index = i
        best = math.hypot(self.x[i] - x, self.y[i] - y)
        for a in (i - 1, i):
            if 0 <= a < n - 1:
                sx, sy = self.x[a + 1] - self.x[a], self.y[a + 1] - self.y[a]
                u = min(max(((x - self.x[a]) * sx + (y - self.y[a]) * sy) / (sx * sx + sy * sy),
                            0.0), 1.0)
                best = min(best, math.hypot(x - self.x[a] - u * sx, y - self.y[a] - u * sy))
        return best

    def __call__(self, plant: Plant, meas: Measurement) -> str | None:
        s = plant.state
        e_d = self.distance_m(s.x_m, s.y_m)
        if not e_d <= self.e_d_limit_m:
            return f"diverged: |e_d| = {e_d:.2f} m > {self.e_d_limit_m:g} m"
        for name, v in reported_signals(meas).items():
            lo, hi = self.ranges.get(name, (-math.inf, math.inf))
            if not lo <= v <= hi:
                return f"diverged: {name} = {v:.4g} outside its DBC range [{lo:g}, {hi:g}]"
        return None
