"""The core's own sin/cos (firmware/core/lat_trig.h) against numpy's float64 sin/cos.

lat_trig exists so the float core computes the same bits on every target (libm's sinf/cosf
differ between glibc and newlib); these tests hold it to the accuracy its header states, in
ulps of the float32 result, over 3·10^6 arguments, plus the edge cases: zeros, quadrant
boundaries, the float32 nearest π and π/2, the end of the exact reduction, huge and non-finite
arguments. The C side is build/bin/lat-trig-dump (tests/trig/lat_trig_dump.c).
"""
from __future__ import annotations

import subprocess
from pathlib import Path

import numpy as np
import pytest

REPO = Path(__file__).resolve().parents[2]
DUMP = REPO / "build" / "bin" / "lat-trig-dump"
EXACT_RAD = 12864.0  # LAT_TRIG_EXACT_RAD


def lat_sincos(x: np.ndarray, tmp: Path) -> tuple[np.ndarray, np.ndarray]:
    x = np.asarray(x, dtype="<f4")
    x.tofile(tmp / "in.f32")
    subprocess.run([str(DUMP), str(tmp / "in.f32"), str(tmp / "out.f32")], check=True)
    out = np.fromfile(tmp / "out.f32", dtype="<f4").reshape(-1, 2)
    assert len(out) == len(x)
    return out[:, 0], out[:, 1]


def ulp_error(got: np.ndarray, exact: np.ndarray) -> np.ndarray:
    """|got − exact| in units of the float32 spacing at the exact value."""
    spacing = np.spacing(np.abs(exact).astype(np.float32)).astype(np.float64)
    return np.abs(got.astype(np.float64) - exact) / spacing


@pytest.mark.parametrize("half_range,bound", [(np.pi, 1.6), (100.0, 1.6), (EXACT_RAD, 2.5)])
def test_ulp_bound_over_a_million_arguments(tmp_path, half_range, bound):
    rng = np.random.default_rng(int(half_range))
    x = rng.uniform(-half_range, half_range, 1_000_000).astype(np.float32)
    s, c = lat_sincos(x, tmp_path)
    xd = x.astype(np.float64)
    worst_s = ulp_error(s, np.sin(xd)).max()
    worst_c = ulp_error(c, np.cos(xd)).max()
    print(f"|x| <= {half_range:g}: worst sin {worst_s:.3f} ulp, cos {worst_c:.3f} ulp")
    assert worst_s <= bound and worst_c <= bound


def test_edge_arguments(tmp_path):
    f32 = np.float32
    quarter = [k * np.pi / 4 for k in range(-16, 17)]
    edges = np.array([0.0, -0.0, 1e-30, -1e-30, 1e-8, 2**-126, f32(np.pi), -f32(np.pi),
                      f32(np.pi / 2), f32(3 * np.pi / 2), EXACT_RAD, -EXACT_RAD]
                     + quarter, dtype=np.float32)
    # the neighbours of each (the quadrant decision flips between them)
    x = np.concatenate([edges, np.nextafter(edges, np.float32(np.inf)),
                        np.nextafter(edges, np.float32(-np.inf))]).astype(np.float32)
    s, c = lat_sincos(x, tmp_path)
    xd = x.astype(np.float64)
    assert ulp_error(s, np.sin(xd)).max() <= 2.5
    assert ulp_error(c, np.cos(xd)).max() <= 2.5
    # sin(±0) is exactly 0 (+0: the header says so), cos(±0) exactly 1
    s0, c0 = lat_sincos(np.array([0.0, -0.0], dtype=np.float32), tmp_path)
    assert list(s0) == [0.0, 0.0] and list(c0) == [1.0, 1.0]


def test_beyond_the_exact_reduction_the_error_stays_below_x_times_2_pow_minus_23(tmp_path):
    rng = np.random.default_rng(7)
    mag = 10.0 ** rng.uniform(np.log10(EXACT_RAD), 6.0, 200_000)
    x = (mag * rng.choice([-1.0, 1.0], mag.size)).astype(np.float32)
    s, c = lat_sincos(x, tmp_path)
    xd = x.astype(np.float64)
    bound = np.abs(xd) * 2.0**-23
    assert np.all(np.abs(s - np.sin(xd)) <= bound)
    assert np.all(np.abs(c - np.cos(xd)) <= bound)


def test_non_finite_arguments_give_nan(tmp_path):
    s, c = lat_sincos(np.array([np.nan, np.inf, -np.inf], dtype=np.float32), tmp_path)
    assert np.all(np.isnan(s)) and np.all(np.isnan(c))


def test_sin_and_cos_are_consistent_with_each_other(tmp_path):
    """sin² + cos² = 1 within the two bounds (a wrong quadrant sign would still pass the
    per-function bounds only by accident; this and the bounds together pin the quadrant)."""
    x = np.linspace(-20.0, 20.0, 400_001, dtype=np.float32)
    s, c = lat_sincos(x, tmp_path)
    sd, cd = s.astype(np.float64), c.astype(np.float64)
    assert np.max(np.abs(sd * sd + cd * cd - 1.0)) < 4e-7
    assert np.all(np.sign(sd) * np.sign(np.sin(x.astype(np.float64))) >= 0)
