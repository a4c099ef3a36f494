"""The default gain table (build/tables/sedan.bin, made by latctl-table gen from
tables/sedan.toml) against the tests' own scipy design of the dare-actuator problem
(tests/python/augmented_tables.py, written from the design spec, not from the generator).

The header is read here with struct (format v2, firmware/core/lat_table.h), so neither the
generator's writer nor latctl.table_file is under its own test: every grid row must be the
augmented DARE's K at that row's speed with the header's weight schedule (q, r linear in v
between the weight speeds), to the float32 rounding of the stored gains; the actuator model's
coefficients must be the exact ZOH ones for the header's delay and lag.
"""

import math
import struct
from pathlib import Path

import numpy as np
import pytest

import augmented_tables as at

ROOT = Path(__file__).resolve().parents[2]
TABLE = ROOT / "build" / "tables" / "sedan.bin"


def header(blob: bytes) -> dict:
    n_rows = struct.unpack_from("<I", blob, 12)[0]
    method, n_seg, n_gains, n_delay = blob[16:20]
    a, b, cf, cr, m, iz, ts, v_min, v_max, delay, lag, phi, g0, g1 = \
        struct.unpack_from("<14f", blob, 20)
    act_m, n_w = struct.unpack_from("<II", blob, 76)
    speeds = struct.unpack_from("<8f", blob, 84)[:n_w]
    q = np.array(struct.unpack_from("<32f", blob, 116)).reshape(8, 4)[:n_w]
    r = struct.unpack_from("<8f", blob, 244)[:n_w]
    segs = [struct.unpack_from("<ffII", blob, 276 + 16 * i) for i in range(n_seg)]
    rows = np.frombuffer(blob, "<f4", n_rows * n_gains, 404).reshape(n_rows, n_gains)
    return dict(method=method, n_gains=n_gains, n_delay=n_delay, vehicle=at.Vehicle(
        a, b, cf, cr, m, iz, delay, lag), ts=ts, act=(phi, g0, g1, act_m), speeds=speeds, q=q,
        r=r, segs=segs, rows=rows.astype(float))


def test_default_table_is_the_augmented_dare():
    if not TABLE.exists():
        pytest.fail(f"{TABLE.relative_to(ROOT)} is missing: run `make` first")
    h = header(TABLE.read_bytes())
    assert h["method"] == 2 and h["n_gains"] == 5 + h["n_delay"]
    v, ts = h["vehicle"], h["ts"]
    assert h["n_delay"] == at.n_delay_states(v.delay, ts)
    m, theta = at.split_delay(v.delay, ts)
    e_new = math.exp(-(ts - theta) / v.lag)
    exact = (math.exp(-ts / v.lag), 1.0 - e_new, e_new * (1.0 - math.exp(-theta / v.lag)))
    assert h["act"][3] == m
    assert np.allclose(h["act"][:3], exact, rtol=2e-7, atol=1e-9)
    worst = 0.0
    for v0, dv, n, first in h["segs"]:
        for j in range(n):
            speed = v0 + dv * j
            q = [np.interp(speed, h["speeds"], h["q"][:, i]) for i in range(4)]
            r = float(np.interp(speed, h["speeds"], h["r"]))
            K = at.design(v, speed, ts, q, r)
            err = float(np.max(np.abs(K - h["rows"][first + j])) / np.max(np.abs(K)))
            assert err < 1e-6, f"row {first + j} at {speed} m/s: {err:.2e} relative"
            worst = max(worst, err)
    print(f"{len(h['rows'])} rows, worst |K_table − K_scipy| / max|K| = {worst:.2e}")
