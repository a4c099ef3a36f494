"""The actuator-aware design (method dare-actuator) and the stability certificate.

Oracles that do not come from the code under test:
- the delayed zero-order hold against a numerical integration of the continuous plant with the
  delayed, piecewise-constant command (scipy.integrate.solve_ivp);
- the augmented DARE's residual and stabilising property, and the road-wheel angle's closed
  form against the 5-state discretisation;
- the certificate's loop matrix against a cycle-by-cycle simulation of the plant (its own
  discretisation of the continuous model) and of the controller as the core runs it (command
  history, actuator estimate, increment law), and its margins by their definition (stable just
  inside, unstable at the reported figure);
- a table made by `latctl-table gen` for a fractional delay (θ ≠ 0), another lag and a q row
  per weight speed: every row against scipy, the certificate against latctl.lqr.
"""

from __future__ import annotations

import re
import subprocess
from pathlib import Path

import numpy as np
import pytest
import scipy.integrate
import scipy.linalg

from latctl import lqr, table_file, vehicle

ROOT = Path(__file__).resolve().parents[2]
TABLE_TOOL = ROOT / "build" / "bin" / "latctl-table"
SEDAN = vehicle.load(ROOT / "tables" / "sedan.toml")
CH = SEDAN.chassis


@pytest.mark.parametrize("delay", [0.0, 0.02, 0.025, 0.0371])
@pytest.mark.parametrize("vx", [2.0, 25.0])
def test_delayed_zoh_is_the_integrated_plant(delay, vx):
    ts, lag = 0.01, 0.12
    Ac, Bc = lqr.actuated_model(CH, vx, lag)
    Phi, G0, G1, m = lqr.delayed_zoh(Ac, Bc, ts, delay)
    rng = np.random.default_rng(3)
    u = rng.normal(0.0, 0.05, 40)          # u[k], k = 0 … 39, held over [k·ts, (k+1)·ts)
    z0 = rng.normal(0.0, 0.1, 5)
    k = 20                                  # integrate period [k·ts, (k+1)·ts] from z(k·ts)

    def w(t: float) -> float:               # the wheel command: u delayed by D
        j = int(np.floor((t - delay) / ts + 1e-12))
        return u[j] if 0 <= j < len(u) else 0.0

    t0, t1 = k * ts, (k + 1) * ts
    # integrate piecewise, switching exactly where the delayed command switches
    edges = sorted({t0, t1, *(j * ts + delay for j in range(len(u)) if t0 < j * ts + delay < t1)})
    z = z0.copy()
    for a, b in zip(edges[:-1], edges[1:]):
        wm = w(0.5 * (a + b))
        sol = scipy.integrate.solve_ivp(lambda t, x: Ac @ x + Bc * wm, (a, b), z, rtol=1e-12,
                                        atol=1e-14, method="DOP853")
        z = sol.y[:, -1]
    predicted = Phi @ z0 + G0 * u[k - m] + G1 * u[k - m - 1]
    np.testing.assert_allclose(predicted, z, rtol=1e-8, atol=1e-11)


@pytest.mark.parametrize("delay", [0.0, 0.03, 0.025, 0.16])
def test_actuator_coefficients_are_the_wheel_row_of_the_plant(delay):
    ts, lag = 0.01, 0.1
    Phi, G0, G1, m = lqr.delayed_zoh(*lqr.actuated_model(CH, 10.0, lag), ts, delay)
    phi, g0, g1, m2 = lqr.actuator_coefficients(ts, lag, delay)
    assert m == m2
    assert Phi[4, 4] == pytest.approx(phi, rel=1e-12) and np.allclose(Phi[4, :4], 0.0)
    assert G0[4] == pytest.approx(g0, rel=1e-10)
    assert G1[4] == pytest.approx(g1, abs=1e-12)
    assert phi + g0 + g1 == pytest.approx(1.0, rel=1e-12)  # unit DC gain


def test_delay_split_takes_float32_whole_periods_as_whole():
    assert lqr.delay_split(float(np.float32(0.03)), float(np.float32(0.01))) == (3, 0.0, 3)
    m, theta, nd = lqr.delay_split(0.025, 0.01)
    assert (m, nd) == (2, 3) and theta == pytest.approx(0.005)
    assert lqr.delay_split(0.0, 0.01) == (0, 0.0, 1)


@pytest.mark.parametrize("vx", [0.05, 1.0, 10.0, 30.0, 50.0])
@pytest.mark.parametrize("delay", [0.0, 0.03, 0.025, 0.08])
def test_augmented_dare_is_solved_and_stabilising(vx, delay):
    ts, lag = 0.01, 0.1
    F, G = lqr.augmented_model(CH, vx, ts, delay, lag)
    q, r = np.array([1.0, 0.0, 1.0, 0.0]), 0.1
    K = lqr.gain(CH, q, r, vx, "dare-actuator", ts, delay, lag)
    assert K.shape == (5 + lqr.delay_split(delay, ts)[2],)
    Q = np.zeros_like(F)
    Q[:4, :4] = np.diag(q) * ts
    R = r / ts
    P = scipy.linalg.solve_discrete_are(F, G, Q, np.array([[R]]))
    res = F.T @ P @ F - P - F.T @ P @ G @ np.linalg.solve(R + G.T @ P @ G, G.T @ P @ F) + Q
    assert np.linalg.norm(res) <= 1e-9 * np.linalg.norm(P)
    assert np.max(np.abs(np.linalg.eigvals(F - G @ K[None, :]))) < 1.0


def simulate_loop(loop: lqr.Loop, vx: float, stiffness: float, extra: float, z0: np.ndarray,
                  steps: int) -> np.ndarray:
    """The loop cycle by cycle: the plant from its own Van Loan discretisation (true delay,
    stiffness), the controller as latctl runs it. Returns |z| per cycle."""
    ch = lqr.Chassis(CH.a, CH.b, CH.cf * stiffness, CH.cr * stiffness, CH.m, CH.iz)
    Ac, Bc = lqr.actuated_model(ch, vx, loop.lag)
    D = loop.delay + extra
    m, theta, _ = lqr.delay_split(D, loop.ts)
    n = 5
    big = np.zeros((n + 2, n + 2))            # [[Ac, B_old, B_new], 0]: both inputs held
    big[:n, :n] = Ac
    E_early = scipy.linalg.expm(np.block([[Ac, Bc[:, None]], [np.zeros((1, 6))]]) * theta)
    E_late = scipy.linalg.expm(np.block([[Ac, Bc[:, None]], [np.zeros((1, 6))]]) *
                               (loop.ts - theta))
    phi_c, g0_c, g1_c, m_c = lqr.actuator_coefficients(loop.ts, loop.lag, loop.delay)
    aware = loop.method == "dare-actuator"
    nd = len(loop.K) - 5 if aware else 0
    sent = [0.0] * 64                       # sent[j] = u[k−1−j]
    z, d_hat, out = z0.copy(), 0.0, []
    for _ in range(steps):
        e = z[:4]
        if aware:
            x = np.concatenate([e, [d_hat], sent[:nd]])
            u = sent[0] - loop.K @ x
        else:
            u = -loop.K @ e
        history = [u] + sent                # history[j] = u[k−j]
        # plant: the first θ of the period under u[k−m−1], the rest under u[k−m]
        z = E_early[:5, :5] @ z + E_early[:5, 5] * history[m + 1]
        z = E_late[:5, :5] @ z + E_late[:5, 5] * history[m]
        d_hat = phi_c * d_hat + g0_c * history[m_c] + g1_c * history[m_c + 1]
        sent = history[:-1]
        out.append(np.linalg.norm(z))
    return np.array(out)


@pytest.mark.parametrize("method", ["dare-actuator", "care"])
def test_loop_matrix_is_the_simulated_loop(method):
    vx, ts = 20.0, 0.01
    q, r = (np.array([1.0, 0.0, 1.0, 0.0]), 0.1) if method == "dare-actuator" else \
        (np.ones(4), 10.0)
    K = lqr.gain(CH, q, r, vx, method, ts, 0.03, 0.1)
    for stiffness, extra in ((1.0, 0.0), (0.8, 0.013), (1.0, 0.2)):
        loop = lqr.Loop(CH, method, ts, 0.03, 0.1, K)
        rho = lqr.spectral_radius(loop, vx, stiffness, extra)
        norms = simulate_loop(loop, vx, stiffness, extra, np.array([0.3, 0, 0.05, 0, 0]), 3000)
        # the late growth/decay rate per cycle is the spectral radius
        rate = (norms[-1] / norms[-501]) ** (1 / 500)
        assert rate == pytest.approx(rho, abs=2e-3), (stiffness, extra, rho, rate)


def test_margins_are_the_stability_boundary():
    vx, ts = 40.0, 0.01
    q, r = SEDAN.weights_at(vx)
    K = lqr.gain(CH, q, r, vx, "dare-actuator", ts, SEDAN.actuator_delay, SEDAN.actuator_lag)
    loop = lqr.Loop(CH, "dare-actuator", ts, SEDAN.actuator_delay, SEDAN.actuator_lag, K)
    margin = lqr.delay_margin(loop, vx)
    assert 0.05 < margin < lqr.DELAY_CAP
    assert lqr.spectral_radius(loop, vx, 1.0, margin) >= 1.0
    assert lqr.spectral_radius(loop, vx, 1.0, margin - lqr.DELAY_RESOLUTION) < 1.0
    for d in np.linspace(0.0, margin - 1e-3, 25):  # no unstable window below it
        assert lqr.spectral_radius(loop, vx, 1.0, d) < 1.0
    low, high = lqr.stiffness_range(loop, vx)
    assert low == pytest.approx(0.1) and 1.4 < high < lqr.STIFFNESS_CAP
    assert lqr.spectral_radius(loop, vx, high, 0.0) >= 1.0
    assert lqr.spectral_radius(loop, vx, high * (1 - 2 * lqr.STIFFNESS_RESOLUTION), 0.0) < 1.0


# ---- a generated table for another actuator and a q row per speed ------------------------

VARIANT = {
    "actuator_delay": "0.025",   # 2.5 periods: θ = 5 ms, g1 ≠ 0
    "actuator_lag": "0.15",
    "weight_speeds": "[0, 15, 35]",
    "q": "[[1, 0, 1, 0], [0.6, 0, 1.5, 0], [0.3, 0.01, 2, 0]]",
    "r": "[0.1, 0.12, 0.2]",
}


@pytest.fixture(scope="module")
def variant(tmp_path_factory: pytest.TempPathFactory):
    text = (ROOT / "tables" / "sedan.toml").read_text()
    for key, value in VARIANT.items():
        text, n = re.subn(rf"(?m)^{key}\s*=.*$", f"{key} = {value}", text)
        assert n == 1, key
    d = tmp_path_factory.mktemp("variant")
    toml, out = d / "v.toml", d / "v.bin"
    toml.write_text(text)
    # two kinks leave the auto grid fewer free boundaries: ≈ 176 rows, more than 8 KiB hold
    p = subprocess.run([str(TABLE_TOOL), "gen", str(toml), "-o", str(out), "--max-bytes",
                        "16384"], capture_output=True, text=True, timeout=600)
    assert p.returncode == 0, p.stderr
    return table_file.load(out), vehicle.load(toml), p.stdout


def test_variant_table_rows_are_scipys_gains(variant):
    t, vf, report = variant
    assert t.n_delay == 3 and t.n_gains == 8 and t.act_m == 2 and t.act_g1 > 0.0
    assert t.q_rows == vf.q_rows and t.weight_speeds == (0.0, 15.0, 35.0)
    assert float(report.split("max_interp_error: ")[1].split()[0]) <= 1e-4
    grid = t.grid()
    K = np.array([lqr.gain(t.chassis, *vf.weights_at(v), v, "dare-actuator", t.ts,
                           t.actuator_delay, t.actuator_lag) for v in grid])
    rel = np.max(np.abs(t.rows - K) / np.max(np.abs(K), axis=0))
    assert rel < 1e-6, rel
    # both kinks of the schedule are segment boundaries
    starts = [s.v0 for s in t.segments]
    for kink in (15.0, 35.0):
        assert any(abs(v - kink) < 1e-5 for v in starts), starts


def test_variant_certificate_matches_numpy(variant):
    t, _, _ = variant
    grid = t.grid()
    for i in np.linspace(0, len(grid) - 1, 7).round().astype(int):
        loop = lqr.Loop(t.chassis, t.method, t.ts, t.actuator_delay, t.actuator_lag, t.rows[i])
        v = float(grid[i])
        assert lqr.spectral_radius(loop, v) == pytest.approx(t.certificate[i, 0], abs=1e-6)
        assert lqr.delay_margin(loop, v) == pytest.approx(t.certificate[i, 1], abs=0.5e-3)
        low, high = lqr.stiffness_range(loop, v)
        assert (low, high) == pytest.approx(tuple(t.certificate[i, 2:]), rel=0.01)


def test_plot_table_draws_gains_and_certificate(tmp_path, capsys):
    from latctl import table_plot

    out = tmp_path / "sedan.png"
    assert table_plot.main([str(ROOT / "tables" / "sedan.bin"), "--certificate", "--log-speed",
                            "-o", str(out)]) == 0
    assert out.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert f"wrote {out}" in capsys.readouterr().out


# ---- the robust design: gen makes the margins the file declares (robust_design.hpp) ----------

# an oversteering car of the sweep (seed 11, draw 15: critical speed 26 m/s) with its EPS
OVERSTEER = {"m": 2457.2463321101477, "iz": 3136.1500125912808, "a": 1.4582208423141014,
             "b": 1.3880488264755244, "cf": -163806.7409992331, "cr": -109370.98277697977,
             "actuator_delay": 0.027911809754708493, "actuator_lag": 0.10399333130621043}
LAMBDA_STEPS = (0.0, 0.125, 0.25, 0.5, 1.0, 2.0, 4.0)  # the documented path's steps


def _gen(toml: Path, out: Path) -> str:
    p = subprocess.run([str(TABLE_TOOL), "gen", str(toml), "-o", str(out), "--max-bytes",
                        "32768"], capture_output=True, text=True, timeout=600)
    assert p.returncode == 0, p.stderr
    return p.stdout


def _knots(report: str) -> list[tuple[float, float, np.ndarray, float, bool]]:
    """gen's robust_knot lines: (v, λ, q, r, met)."""
    out = []
    for m in re.finditer(r"(?m)^robust_knot: v (\S+) lambda (\S+) q \[(.*)\] r (\S+) (met|short)$",
                         report):
        out.append((float(m[1]), float(m[2]), np.array([float(x) for x in m[3].split(",")]),
                    float(m[4]), m[5] == "met"))
    return out


def _corner(t, vf, k_row, v) -> float:
    loop = lqr.Loop(t.chassis, t.method, t.ts, t.actuator_delay, t.actuator_lag, k_row)
    return lqr.corner_radius(loop, v, vf.min_delay_margin, tuple(vf.min_stiffness_factor_range))


@pytest.fixture(scope="module")
def oversteer(tmp_path_factory: pytest.TempPathFactory):
    text = (ROOT / "tables" / "sedan.toml").read_text()
    for key, value in OVERSTEER.items():
        text, n = re.subn(rf"(?m)^{key}\s*=[^#\n]*", f"{key} = {value!r} ", text)
        assert n == 1, key
    d = tmp_path_factory.mktemp("oversteer")
    toml, out = d / "car.toml", d / "car.bin"
    toml.write_text(text)
    report = _gen(toml, out)
    return table_file.load(out), vehicle.load(toml), report


def test_the_sedan_keeps_its_weights_and_meets_every_corner():
    """The default file already tolerates its corners: gen changes nothing, and the oracle
    agrees at every row (50 ms more delay with the stiffness factor at 0.7, 1 and 1.4)."""
    t = table_file.load(ROOT / "tables" / "sedan.bin")
    grid = t.grid()
    worst = max(_corner(t, SEDAN, t.rows[i], float(grid[i])) for i in range(len(grid)))
    assert worst < 1.0, worst
    report = subprocess.run([str(TABLE_TOOL), "gen", str(ROOT / "tables" / "sedan.toml"), "-o",
                             "/dev/null"], capture_output=True, text=True, timeout=600).stdout
    assert f"file weights kept; 0 of {len(grid)} rows miss a corner" in report, report
    assert "robust_knot" not in report


def test_robust_knots_are_on_the_documented_path(oversteer):
    t, vf, report = oversteer
    knots = _knots(report)
    assert "weights moved along the path" in report
    speeds = [k[0] for k in knots]
    assert speeds == pytest.approx([0.01, 10, 20, 30, 40, 50], abs=1e-6)
    assert any(lam > 0 for _, lam, *_ in knots)
    for v, lam, q, r, _ in knots:
        assert lam in LAMBDA_STEPS
        q_path, r_path = lqr.path_weights(*vf.weights_at(v), lam)
        assert q == pytest.approx(q_path, rel=1e-6) and r == pytest.approx(r_path, rel=1e-6)
    # the header keeps the file's schedule (latctld compares it with the file)
    assert t.q_rows == vf.q_rows and t.r_rows == vf.r_rows


def test_robust_rows_are_scipys_gains_of_the_moved_schedule(oversteer):
    t, _, report = oversteer
    knots = _knots(report)
    kv = np.array([k[0] for k in knots])
    grid = t.grid()
    for i in np.linspace(0, len(grid) - 1, 9).round().astype(int):
        v = float(grid[i])
        q = np.array([np.interp(v, kv, [k[2][j] for k in knots]) for j in range(4)])
        r = float(np.interp(v, kv, [k[3] for k in knots]))
        K = lqr.gain(t.chassis, q, r, v, "dare-actuator", t.ts, t.actuator_delay, t.actuator_lag)
        assert np.max(np.abs(t.rows[i] - K) / np.max(np.abs(K))) < 1e-5, v
    # every interior knot where the moved weights bend is a segment boundary of the grid
    starts = [s.v0 for s in t.segments]
    for (v0, _, q0, r0, _), (v, _, q, r, _), (v1, _, q1, r1, _) in zip(knots, knots[1:],
                                                                        knots[2:]):
        f = (v - v0) / (v1 - v0)
        if not np.allclose(np.append(q, r), np.append(q0 + f * (q1 - q0), r0 + f * (r1 - r0)),
                           rtol=1e-6, atol=1e-9):
            assert any(abs(s - v) < 1e-4 for s in starts), (v, starts)


def test_robust_corners_are_numpys(oversteer):
    """The oracle's corner radius at every row: below 1 on every row gen does not report short,
    and exactly as many rows at or above 1 as gen reports; with the file's own weights the same
    car misses a corner at a knot gen moved (the change was needed)."""
    t, vf, report = oversteer
    grid = t.grid()
    radii = np.array([_corner(t, vf, t.rows[i], float(grid[i])) for i in range(len(grid))])
    short = int(re.search(r"(\d+) of \d+ rows miss a corner", report)[1])
    assert int(np.sum(radii >= 1.0)) == short
    moved = [v for v, lam, *_ in _knots(report) if lam > 0]
    file_radii = []
    for v in moved:
        K = lqr.gain(t.chassis, *vf.weights_at(v), v, "dare-actuator", t.ts, t.actuator_delay,
                     t.actuator_lag)
        file_radii.append(_corner(t, vf, K, v))
    assert max(file_radii) >= 1.0, file_radii
