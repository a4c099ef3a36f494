"""Load a vehicle file (tables/*.toml) with tomllib, into plain float64 data.

The keys are those of firmware/config/vehicle_file.h. The C side stores every number as float32
and the table generator solves with those float32 values widened to double, so `load(...,
as_float32=True)` (the default) rounds each number the same way: then the Python oracle solves
exactly the problem the generator solved.
"""

from __future__ import annotations

import tomllib
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from .lqr import METHODS, Chassis

THETA_REFS = ("seed", "apollo")
GRIDS = ("auto", "uniform")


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


class VehicleFileError(ValueError):
    """A missing or bad key; the message names it."""


def _num(doc: dict, key: str, f32: bool) -> float:
    if key not in doc:
        raise VehicleFileError(f"missing key '{key}'")
    v = doc[key]
    if isinstance(v, bool) or not isinstance(v, (int, float)):
        raise VehicleFileError(f"key '{key}': must be a number (got {v!r})")
    return float(np.float32(v)) if f32 else float(v)


def _choice(doc: dict, key: str, allowed: tuple[str, ...]) -> str:
    if key not in doc:
        raise VehicleFileError(f"missing key '{key}'")
    v = doc[key]
    if v not in allowed:
        raise VehicleFileError(f"key '{key}': must be one of {allowed} (got {v!r})")
    return v


def parse(doc: dict, as_float32: bool = True) -> VehicleFile:
    """Build a VehicleFile from a parsed TOML document (a dict)."""
    f32 = as_float32
    ch = Chassis(*(_num(doc, k, f32) for k in ("a", "b", "cf", "cr", "m", "iz")))
    q = doc.get("q")
    if not (isinstance(q, list) and len(q) == 4):
        raise VehicleFileError("key 'q': must be a list of four numbers")
    qv = tuple(_num({"q": x}, "q", f32) for x in q)
    grid = _choice(doc, "grid", GRIDS)
    return VehicleFile(
        chassis=ch,
        q=qv,  # type: ignore[arg-type]
        r=_num(doc, "r", f32),
        method=_choice(doc, "method", METHODS),
        ts=_num(doc, "ts", f32),
        v_min=_num(doc, "v_min", f32),
        v_max=_num(doc, "v_max", f32),
        grid=grid,
        grid_step=_num(doc, "grid_step", f32) if grid == "uniform" else None,
        max_steer=_num(doc, "max_steer", f32),
        max_steer_rate=_num(doc, "max_steer_rate", f32),
        preview_time=_num(doc, "preview_time", f32),
        theta_ref=_choice(doc, "theta_ref", THETA_REFS),
        engage_speed=_num(doc, "engage_speed", f32),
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
