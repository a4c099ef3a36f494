"""Load a vehicle file (tables/*.toml) with tomllib, into plain float64 data.

The keys are those of firmware/config/vehicle_file.h; every field of VehicleFile is named as its
key (units as there: s, m, rad, N·m). The C side stores every number as float32 and the table
generator solves with those float32 values widened to double, so `load(..., as_float32=True)`
(the default) rounds each number the same way: then the Python oracle solves exactly the
problem the generator solved.

The weight schedule: `weight_speeds` (one speed, 0, without the key), `q_rows` and `r_rows`
one per speed (a single q row or r given for several speeds is repeated); `weights_at(v)`
interpolates linearly in v, clamped at the ends. `q` and `r` are the first row's (the only one
without weight_speeds).
"""

from __future__ import annotations

import math
import tomllib
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from .lqr import METHODS, Chassis

THETA_REFS = ("seed", "apollo")
GRIDS = ("auto", "uniform")
MAX_WEIGHTS = 8
MAX_DELAY_STATES = 16

# optional keys: default, and the range check (lo, hi, lo_open, hi_open) of vehicle_file.h
OPTIONAL = {
    "max_feedback_lat_error": (0.3, (0.0, math.inf, True, False)),
    "min_delay_margin": (0.05, (0.0, 1.0, False, False)),
    "engage_blend_time": (1.0, (0.0, 10.0, False, False)),
    "engage_max_lat_error": (1.0, (0.0, math.inf, True, False)),
    "engage_max_heading_error": (0.2, (0.0, math.pi, True, False)),
    "driver_torque_threshold": (1.5, (0.0, math.inf, True, False)),
    "driver_override_time": (0.1, (0.0, 10.0, False, False)),
    "driver_release_time": (1.0, (0.0, 10.0, False, False)),
    "actuator_mismatch_tolerance": (0.05, (0.0, math.inf, True, False)),
    "actuator_mismatch_time": (0.3, (0.0, 10.0, True, False)),
    "max_lat_accel": (3.0 + 9.81 * 0.06, (0.0, math.inf, True, False)),
    "max_lat_jerk": (5.0, (0.0, math.inf, True, False)),
}


@dataclass(frozen=True)
class VehicleFile:
    chassis: Chassis
    q: tuple[float, float, float, float]
    r: float
    method: str
    ts: float
    v_min: float
    v_max: float
    grid: str
    grid_step: float | None
    max_steer: float
    max_steer_rate: float
    preview_time: float
    theta_ref: str
    engage_speed: float
    actuator_delay: float
    actuator_lag: float
    weight_speeds: tuple[float, ...] = (0.0,)
    q_rows: tuple[tuple[float, float, float, float], ...] = ()
    r_rows: tuple[float, ...] = ()
    max_feedback_lat_error: float = 0.3
    min_delay_margin: float = 0.05
    min_stiffness_factor_range: tuple[float, float] = (0.7, 1.4)
    engage_blend_time: float = 1.0
    engage_max_lat_error: float = 1.0
    engage_max_heading_error: float = 0.2
    driver_torque_threshold: float = 1.5
    driver_override_time: float = 0.1
    driver_release_time: float = 1.0
    actuator_mismatch_tolerance: float = 0.05
    actuator_mismatch_time: float = 0.3
    max_lat_accel: float = 3.0 + 9.81 * 0.06
    max_lat_jerk: float = 5.0

    def weights_at(self, v: float) -> tuple[np.ndarray, float]:
        """(q, r) at speed v: linear between the weight speeds, clamped at the ends."""
        return interpolate_weights(self.weight_speeds, self.q_rows or (self.q,),
                                   self.r_rows or (self.r,), v)


def interpolate_weights(speeds, q_rows, r_rows, v: float) -> tuple[np.ndarray, float]:
    """The schedule's (q, r) at v (float64): np.interp per element, which clamps at the ends."""
    s = np.asarray(speeds, dtype=float)
    qs = np.asarray(q_rows, dtype=float).reshape(len(s), 4)
    q = np.array([np.interp(v, s, qs[:, i]) for i in range(4)])
    return q, float(np.interp(v, s, np.asarray(r_rows, dtype=float)))


class VehicleFileError(ValueError):
    """A missing or bad key; the message names it."""


def _f(v: float, f32: bool) -> float:
    return float(np.float32(v)) if f32 else float(v)


def _num(doc: dict, key: str, f32: bool) -> float:
    if key not in doc:
        raise VehicleFileError(f"missing key '{key}'")
    v = doc[key]
    if isinstance(v, bool) or not isinstance(v, (int, float)):
        raise VehicleFileError(f"key '{key}': must be a number (got {v!r})")
    return _f(v, f32)


def _numbers(doc: dict, key: str, f32: bool, lo: int, hi: int) -> tuple[float, ...]:
    v = doc[key]
    if not (isinstance(v, list) and lo <= len(v) <= hi):
        raise VehicleFileError(f"key '{key}': must be a list of {lo}..{hi} numbers")
    return tuple(_num({key: x}, key, f32) for x in v)


def _choice(doc: dict, key: str, allowed: tuple[str, ...]) -> str:
    if key not in doc:
        raise VehicleFileError(f"missing key '{key}'")
    v = doc[key]
    if v not in allowed:
        raise VehicleFileError(f"key '{key}': must be one of {allowed} (got {v!r})")
    return v


def _in_range(key: str, v: float, rng: tuple[float, float, bool, bool]) -> float:
    lo, hi, lo_open, hi_open = rng
    if not ((v > lo if lo_open else v >= lo) and (v < hi if hi_open else v <= hi)):
        raise VehicleFileError(f"key '{key}': {v} is out of range")
    return v


def _schedule(doc: dict, f32: bool):
    """weight_speeds, q_rows, r_rows (expanded to one per speed)."""
    q = doc.get("q")
    nested = isinstance(q, list) and len(q) > 0 and isinstance(q[0], list)
    if "weight_speeds" not in doc:
        if nested or isinstance(doc.get("r"), list):
            raise VehicleFileError("one q row or r per speed needs weight_speeds")
        speeds: tuple[float, ...] = (0.0,)
    else:
        speeds = _numbers(doc, "weight_speeds", f32, 1, MAX_WEIGHTS)
        if any(b <= a for a, b in zip(speeds, speeds[1:])):
            raise VehicleFileError("key 'weight_speeds': must be strictly increasing")
    rows_in = q if nested else [q]
    if not all(isinstance(row, list) and len(row) == 4 for row in rows_in):
        raise VehicleFileError("key 'q': must be four numbers, or rows of four")
    rows = [tuple(_num({"q": x}, "q", f32) for x in row) for row in rows_in]
    if len(rows) not in (1, len(speeds)):
        raise VehicleFileError(f"key 'q': expected 1 or {len(speeds)} rows")
    r_in = doc.get("r")
    r = _numbers(doc, "r", f32, 1, MAX_WEIGHTS) if isinstance(r_in, list) else (_num(doc, "r", f32),)
    if len(r) not in (1, len(speeds)):
        raise VehicleFileError(f"key 'r': expected 1 or {len(speeds)} numbers")
    n = len(speeds)
    return speeds, tuple(rows * n if len(rows) == 1 else rows), tuple(r * n if len(r) == 1 else r)


def parse(doc: dict, as_float32: bool = True) -> VehicleFile:
    """Build a VehicleFile from a parsed TOML document (a dict)."""
    f32 = as_float32
    ch = Chassis(*(_num(doc, k, f32) for k in ("a", "b", "cf", "cr", "m", "iz")))
    speeds, q_rows, r_rows = _schedule(doc, f32)
    grid = _choice(doc, "grid", GRIDS)
    ts = _num(doc, "ts", f32)
    delay = _in_range("actuator_delay", _num(doc, "actuator_delay", f32), (0.0, 0.16, False, False))
    lag = _in_range("actuator_lag", _num(doc, "actuator_lag", f32),
                    (float(np.float32(0.005)) if f32 else 0.005, 2.0, False, False))
    opt = {k: _in_range(k, _num(doc, k, f32) if k in doc else _f(d, f32), rng)
           for k, (d, rng) in OPTIONAL.items()}
    stiff = (_numbers(doc, "min_stiffness_factor_range", f32, 2, 2)
             if "min_stiffness_factor_range" in doc else (_f(0.7, f32), _f(1.4, f32)))
    if not (0.0 < stiff[0] <= 1.0 <= stiff[1] <= 10.0):
        raise VehicleFileError("key 'min_stiffness_factor_range': must be [lo, hi], lo <= 1 <= hi")
    return VehicleFile(
        chassis=ch,
        q=q_rows[0],  # type: ignore[arg-type]
        r=r_rows[0],
        method=_choice(doc, "method", METHODS),
        ts=ts,
        v_min=_num(doc, "v_min", f32),
        v_max=_num(doc, "v_max", f32),
        grid=grid,
        grid_step=_num(doc, "grid_step", f32) if grid == "uniform" else None,
        max_steer=_num(doc, "max_steer", f32),
        max_steer_rate=_num(doc, "max_steer_rate", f32),
        preview_time=_num(doc, "preview_time", f32),
        theta_ref=_choice(doc, "theta_ref", THETA_REFS),
        engage_speed=_num(doc, "engage_speed", f32),
        actuator_delay=delay,
        actuator_lag=lag,
        weight_speeds=speeds,
        q_rows=q_rows,  # type: ignore[arg-type]
        r_rows=r_rows,
        min_stiffness_factor_range=stiff,  # type: ignore[arg-type]
        **opt,
    )


def load(path: str | Path, as_float32: bool = True) -> VehicleFile:
    """Read and parse a vehicle file; errors name the file and the key."""
    p = Path(path)
    try:
        with p.open("rb") as f:
            doc = tomllib.load(f)
        return parse(doc, as_float32)
    except (tomllib.TOMLDecodeError, VehicleFileError) as e:
        raise VehicleFileError(f"{p}: {e}") from e
