"""The gain tables made by `make` (build/tables/NAME.bin from tables/NAME.toml) against scipy.

- every grid row of `latctl-table dump T --csv` is scipy's LQR gain at that speed (the weight
  schedule interpolated there; for dare-actuator the augmented DARE built here from the
  equations), to 1e-6 of each gain's largest magnitude (float32 storage alone costs 6e-8);
- `latctl-table dump T --at` (the C core's lookup) at 200 random speeds in 0.01 … 50 m/s is
  within 1e-4 of scipy's exact gain (the issue's size/accuracy bound), and within float32
  rounding of this package's own float64 interpolation of the same rows;
- the header, read by latctl.table_file (zlib CRC), holds exactly the vehicle file's values;
- the default table fits in 8 KiB;
- the stored stability certificate equals latctl.lqr's independent numpy computation of the
  same loop (spectral radius 1e-6, delay margin 0.5 ms, stiffness range 1 %) at a spread of
  rows and at the worst ones.
The binaries are built by `make`; if they are missing these tests fail (never skip).
"""

import functools
import io
import subprocess
from pathlib import Path

import numpy as np
import pytest

from latctl import lqr, table_file, vehicle

ROOT = Path(__file__).resolve().parents[2]
TABLE_TOOL = ROOT / "build" / "bin" / "latctl-table"
NAMES = sorted(p.stem for p in (ROOT / "tables").glob("*.toml"))
EPS32 = 2.0 ** -24  # float32 unit roundoff


def test_the_lecture_and_default_tables_are_among_them():
    assert {"sedan", "sedan-lecture"} <= set(NAMES)


def require(path: Path) -> Path:
    if not path.exists():
        pytest.fail(f"{path.relative_to(ROOT)} is missing: run `make` first")
    return path


def dump(table: Path, *args: str) -> np.ndarray:
    out = subprocess.run([str(require(TABLE_TOOL)), "dump", str(table), *args],
                         check=True, capture_output=True, text=True).stdout
    header, *_ = out.splitlines()
    assert header.startswith("v,k1,k2,k3,k4")
    return np.loadtxt(io.StringIO(out), delimiter=",", skiprows=1, ndmin=2)


def load(name: str):
    t = table_file.load(require(ROOT / "build" / "tables" / f"{name}.bin"))
    return t, vehicle.load(ROOT / "tables" / f"{name}.toml")


def exact(t: table_file.Table, v: float) -> np.ndarray:
    """scipy's gain for the problem in the table's header (the generator's float32 inputs)."""
    q, r = t.weights_at(v)
    return lqr.gain(t.chassis, q, r, v, t.method, t.ts, t.actuator_delay, t.actuator_lag)


@functools.lru_cache(maxsize=None)
def gain_scale(name: str) -> np.ndarray:
    """max over 0.01 … 50 m/s of |K_i| (scipy, 501 speeds): what "relative" errors divide by."""
    t, _ = load(name)
    return np.max(np.abs([exact(t, v) for v in np.linspace(0.01, 50.0, 501)]), axis=0)


@pytest.mark.parametrize("name", NAMES)
def test_header_matches_vehicle_file(name):
    t, vf = load(name)
    assert t.chassis == vf.chassis
    assert t.q_rows == vf.q_rows and t.r_rows == vf.r_rows and t.weight_speeds == vf.weight_speeds
    assert t.method == vf.method and t.ts == vf.ts
    assert (t.actuator_delay, t.actuator_lag) == (vf.actuator_delay, vf.actuator_lag)
    assert (t.v_min, t.v_max) == (vf.v_min, vf.v_max)
    grid = t.grid()
    assert grid[0] == pytest.approx(vf.v_min, rel=1e-6)
    assert grid[-1] == pytest.approx(vf.v_max, rel=1e-6)
    # non-decreasing; a segment's last speed and the next one's first coincide up to float32
    # rounding of v0 + dv·(n − 1)
    assert np.all(np.diff(grid) >= -1e-5 * grid[1:])
    if vf.grid == "uniform":
        assert len(t.segments) == 1 and t.segments[0].dv == pytest.approx(vf.grid_step)


@pytest.mark.parametrize("name", NAMES)
def test_every_grid_row_is_scipys_gain(name):
    t, _ = load(name)
    rows = dump(Path(require(ROOT / "build" / "tables" / f"{name}.bin")), "--csv")
    # the dump prints what the file holds (%.9g round-trips float32 exactly)
    np.testing.assert_array_equal(rows[:, 1:].astype(np.float32), t.rows.astype(np.float32))
    np.testing.assert_allclose(rows[:, 0], t.grid(), rtol=4 * EPS32)
    K = np.array([exact(t, v) for v in rows[:, 0]])
    rel = np.max(np.abs(rows[:, 1:] - K) / gain_scale(name))
    print(f"{name}: {len(rows)} rows, worst |K_table − K_scipy| / max|K_i| = {rel:.2e}")
    assert rel < 1e-6


@pytest.mark.parametrize("name", NAMES)
def test_interpolated_gains_match_exact_gains(name):
    t, vf = load(name)
    rng = np.random.default_rng(20261214)
    speeds = np.concatenate([[0.01, 50.0], rng.uniform(0.01, 50.0, 200)]).astype(np.float32)
    out = dump(ROOT / "build" / "tables" / f"{name}.bin",
               "--at", ",".join(f"{v:.9g}" for v in speeds))
    np.testing.assert_array_equal(out[:, 0].astype(np.float32), speeds)
    K_exact = np.array([exact(t, float(v)) for v in speeds])
    rel = np.max(np.abs(out[:, 1:] - K_exact) / gain_scale(name))
    print(f"{name}: worst interpolated |K − K_exact| / max|K_i| = {rel:.2e} "
          f"({t.total_bytes} bytes)")
    assert rel <= 1e-4
    # the C lookup is the float64 interpolation of the same rows up to float32 rounding: a few
    # roundings of the gain, plus the fraction's rounding times the cell's gain step
    ours = np.array([t.gain_at(float(v)) for v in speeds])
    step = np.max(np.abs(np.diff(t.rows, axis=0)), axis=0)
    dv_min = min(s.dv for s in t.segments)
    tol = 8 * EPS32 * (np.abs(ours) + step * (1 + 2 * speeds[:, None] / dv_min))
    assert np.all(np.abs(out[:, 1:] - ours) <= tol)


def test_default_table_size_bound():
    t, vf = load("sedan")
    assert vf.grid == "auto"
    assert t.total_bytes <= 8 * 1024


def certificate_rows(t: table_file.Table, n_spread: int) -> list[int]:
    """n_spread rows spread over the grid, plus the rows holding the worst figures."""
    n = len(t.rows)
    rows = set(np.linspace(0, n - 1, n_spread).round().astype(int).tolist())
    c = t.certificate
    rows |= {int(np.argmax(c[:, 0])), int(np.argmin(c[:, 1])), int(np.argmax(c[:, 2])),
             int(np.argmin(c[:, 3]))}
    return sorted(rows)


@pytest.mark.parametrize("name", NAMES)
def test_certificate_matches_the_numpy_loop(name):
    t, _ = load(name)
    grid = t.grid()
    for i in certificate_rows(t, 6 if len(t.rows) > 1000 else 14):
        v = float(grid[i])
        loop = lqr.Loop(t.chassis, t.method, t.ts, t.actuator_delay, t.actuator_lag, t.rows[i])
        rho = lqr.spectral_radius(loop, v)
        margin = lqr.delay_margin(loop, v)
        low, high = lqr.stiffness_range(loop, v)
        stored = t.certificate[i]
        print(f"{name} v = {v:.4g}: rho {rho:.6f}/{stored[0]:.6f}, margin {1e3 * margin:.1f}/"
              f"{1e3 * stored[1]:.1f} ms, stiffness [{low:.4f}, {high:.4f}]/[{stored[2]:.4f}, "
              f"{stored[3]:.4f}]")
        assert abs(rho - stored[0]) <= 1e-6
        assert abs(margin - stored[1]) <= 0.5e-3
        assert stored[2] == pytest.approx(low, rel=0.01)
        assert stored[3] == pytest.approx(high, rel=0.01)


def test_default_table_delay_margin_bound():
    t, _ = load("sedan")
    assert t.method == "dare-actuator"
    assert np.all(t.certificate[t.grid() >= 1.0, 1] >= 0.050)
