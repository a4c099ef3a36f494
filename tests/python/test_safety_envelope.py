"""The safety envelope (firmware/safety/safety_envelope.h) against an independent float64
oracle of the same steady-state bicycle relation, a_y = v²·δ / (L + max(K, 0)·v²) (an
oversteering car is bounded kinematically, v²·δ/L), on random
(speed, command, previous command) triples in raw STEER_ANGLE steps (the DBC's 1e-4 rad).

The oracle derives L and K itself from the vehicle parameters and checks two things:
- the C answer is the oracle's clamp of the command (exactly, except where a bound lands within
  1e-4 of a raw step, where float32 and float64 may floor to neighbouring steps);
- whatever it answers is inside the envelope: its steady-state lateral acceleration ≤
  max_lat_accel and its change from the previous frame ≤ max_lat_jerk·cycle (in a_y), both
  within max_steer / max_steer_rate (+ one step for rounding) — unless the previous frame itself
  was beyond the angle bound, where only the angle bound is required. "Within" allows the
  envelope's documented thousandth of a step (1e-7 rad) of float32 slack.
"""
from __future__ import annotations

import math
import os
import subprocess
from pathlib import Path

import cantools
import numpy as np
import pytest

REPO = Path(__file__).resolve().parents[2]
# LATCTL_ENVELOPE_CLI runs the same tests against another build of the program (make mutation)
CLI = Path(os.environ.get("LATCTL_ENVELOPE_CLI", REPO / "build" / "tests" / "envelope_cli"))
N_TRIPLES = 12000

SEDAN = dict(a=1.015, b=1.895, cf=-110000.0, cr=-110000.0, m=1412.0, max_lat_accel=3.0 + 9.81 * 0.06,
             max_lat_jerk=5.0, max_steer=0.6, max_steer_rate=0.4, cycle=0.01)
# stiffer rear than front: strong understeer; and a front-heavy oversteering car whose critical
# speed (~29 m/s) lies inside the DBC's speed range (bounded kinematically: K taken as 0)
UNDERSTEER = dict(SEDAN, a=1.2, b=1.5, cf=-60000.0, cr=-180000.0, m=2200.0)
OVERSTEER = dict(SEDAN, a=1.8, b=1.0, cf=-150000.0, cr=-70000.0, m=1500.0, max_lat_accel=6.0,
                 max_lat_jerk=12.0, max_steer=0.5, max_steer_rate=0.8, cycle=0.02)


def steer_lsb() -> float:
    db = cantools.database.load_file(str(REPO / "dbc" / "latctl.dbc"))
    return float(db.get_message_by_name("STEERING_CMD").get_signal_by_name("STEER_ANGLE").scale)


def f32(x: float) -> float:
    return float(np.float32(x))


def run_cli(p: dict, lsb: float, triples: np.ndarray) -> np.ndarray:
    args = [str(CLI)] + [repr(f32(p[k])) for k in ("a", "b", "cf", "cr", "m", "max_lat_accel",
                                                   "max_lat_jerk", "max_steer", "max_steer_rate",
                                                   "cycle")] + [repr(lsb)]
    text = "".join(f"{float(v)!r} {int(r)} {int(q)}\n" for v, r, q in triples)
    out = subprocess.run(args, input=text, capture_output=True, text=True, check=True).stdout
    return np.array([[int(t) for t in line.split()] for line in out.splitlines()])


def oracle_geom(p: dict, v: float) -> float:
    """rad of δ per m/s² of steady-state lateral acceleration at speed v (float64)."""
    a, b, cf, cr, m = (f32(p[k]) for k in ("a", "b", "cf", "cr", "m"))
    L = a + b
    K = m / L * (b / -cf - a / -cr)  # understeer gradient (cornering stiffness negative)
    K = max(K, 0.0)                  # oversteer: the kinematic bound a_y = v²·δ/L
    v = abs(v)
    if v == 0.0:
        return math.inf
    return (L + K * v * v) / (v * v)


SLACK = 1e-3  # a bound within a thousandth of a step counts as that step


def oracle_bounds(p: dict, lsb: float, v: float) -> tuple[float, float, float]:
    """(angle bound, rate bound, jerk bound) in raw steps, before flooring."""
    g = oracle_geom(p, v)
    A = min(f32(p["max_steer"]), f32(p["max_lat_accel"]) * g)
    rate = f32(p["max_steer_rate"]) * f32(p["cycle"])
    jerk = f32(p["max_lat_jerk"]) * f32(p["cycle"]) * g
    return A / lsb, rate / lsb, jerk / lsb


def clamp(x: int, lo: int, hi: int) -> int:
    return min(max(x, lo), hi)


def oracle_outputs(p: dict, lsb: float, v: float, raw: int, prev: int) -> set[int]:
    A, R, J = oracle_bounds(p, lsb, v)
    near = 1e-4  # float32 and float64 may floor a bound this close to a step differently

    def floors(x: float) -> set[int]:
        if not math.isfinite(x):
            return {10**9}
        return {max(math.floor(x + SLACK - near), 0), max(math.floor(x + SLACK + near), 0)}
    outs = set()
    for a in floors(A):
        for r in floors(R):
            for j in floors(J):
                s = min(r + 1, j)  # one step of rounding allowance on the rate part only
                outs.add(clamp(clamp(raw, prev - s, prev + s), -a, a))
    return outs


def random_triples(rng: np.random.Generator, n: int) -> np.ndarray:
    v = rng.uniform(-10.0, 70.0, n).astype(np.float32).astype(float)
    v[: n // 50] = 0.0                                   # standing
    v[n // 50: n // 25] = rng.uniform(0.0, 0.5, n // 25 - n // 50)  # creeping
    raw = rng.integers(-8000, 8001, n)
    prev = np.where(rng.random(n) < 0.5, raw + rng.integers(-60, 61, n), rng.integers(-8000, 8001, n))
    prev = np.clip(prev, -8000, 8000)
    return np.stack([v, raw, prev], axis=1)


@pytest.fixture(scope="module")
def lsb() -> float:
    assert CLI.exists(), f"{CLI} not built (make build/tests/envelope_cli)"
    return steer_lsb()


@pytest.mark.parametrize("name,p", [("sedan", SEDAN), ("understeer", UNDERSTEER),
                                    ("oversteer", OVERSTEER)])
def test_envelope_matches_the_oracle_on_random_triples(lsb, name, p):
    rng = np.random.default_rng(11270 + len(name))
    triples = random_triples(rng, N_TRIPLES)
    got = run_cli(p, lsb, triples)
    assert got.shape == (N_TRIPLES, 2)
    a_max, j_max = f32(p["max_lat_accel"]), f32(p["max_lat_jerk"])
    cyc, max_steer, max_rate = f32(p["cycle"]), f32(p["max_steer"]), f32(p["max_steer_rate"])
    n_clamped = 0
    for (v, raw, prev), (out, flag) in zip(triples, got):
        raw, prev = int(raw), int(prev)
        assert out in oracle_outputs(p, lsb, v, raw, prev), (v, raw, prev, out)
        assert flag == int(out != raw)
        n_clamped += flag
        g = oracle_geom(p, v)
        delta = out * lsb
        tol = 1.01 * SLACK * lsb  # the documented thousandth of a step (1e-7 rad)
        assert abs(delta) <= max_steer + tol
        if math.isfinite(g):
            assert abs(delta) <= a_max * g + tol, (v, raw, prev, out)  # a_y ≤ max_lat_accel
        A, _, _ = oracle_bounds(p, lsb, v)
        if abs(prev) <= math.floor(A - 1e-3):  # the previous frame was inside: step bound holds
            step = abs(out - prev) * lsb
            assert step <= max_rate * cyc + lsb + tol
            if math.isfinite(g):
                assert step <= j_max * cyc * g + tol, (v, raw, prev, out)  # jerk ≤ max_lat_jerk
    # the random draw exercised both sides of the envelope
    assert 0.2 * N_TRIPLES < n_clamped < 0.98 * N_TRIPLES, n_clamped


def test_inside_commands_pass_unchanged(lsb):
    """Commands strictly inside both bounds are sent as asked (no needless clamping)."""
    rng = np.random.default_rng(7)
    rows = []
    for v in rng.uniform(0.5, 60.0, 2000):
        A, R, J = oracle_bounds(SEDAN, lsb, v)
        a, s = int(math.floor(A)) - 1, int(math.floor(min(R, J))) - 1
        if a < 1 or s < 1:
            continue
        prev = int(rng.integers(-a, a + 1))
        raw = clamp(prev + int(rng.integers(-s, s + 1)), -a, a)
        rows.append((f32(v), raw, prev))
    got = run_cli(SEDAN, lsb, np.array(rows, dtype=float))
    assert len(rows) > 1500
    assert all(out == r[1] and flag == 0 for r, (out, flag) in zip(rows, got))


def test_sedan_figures_at_30_m_s(lsb):
    """The numbers the README quotes: at 30 m/s the sedan may hold 0.0255 rad (3.59 m/s²) and
    move 3 steps (3e-4 rad, 4.2 m/s³ of the allowed 5) per 10 ms cycle."""
    got = run_cli(SEDAN, lsb, np.array([[30.0, 8000, 0], [30.0, 8000, 8000], [30.0, -8000, 0]]))
    assert got[0].tolist() == [3, 1]
    A, _, _ = oracle_bounds(SEDAN, lsb, 30.0)
    assert got[1].tolist() == [math.floor(A), 1] and math.floor(A) == 255
    assert got[2].tolist() == [-3, 1]


def test_full_lock_and_the_rate_limit_are_not_clamped_at_low_speed(lsb):
    """0.6 rad is 6000 steps and a 0.4 rad/s step 40 (+1 for rounding): a controller within
    max_steer / max_steer_rate is never clamped where they, not ISO, bind."""
    got = run_cli(SEDAN, lsb, np.array([[1.0, 6000, 5990], [1.0, -6000, -5960], [1.0, 41, 0],
                                        [1.0, 42, 0], [0.0, 6001, 6000]]))
    assert got.tolist() == [[6000, 0], [-6000, 0], [41, 0], [41, 1], [6000, 1]]


def test_an_oversteering_car_is_bounded_kinematically_beyond_its_critical_speed(lsb):
    """Above the critical speed (~29 m/s here) the steady state does not exist; the bound is
    a_y = v²·δ/L, so the car still steers (no zero-angle cliff)."""
    v = 40.0
    L = f32(OVERSTEER["a"]) + f32(OVERSTEER["b"])
    want = math.floor(f32(OVERSTEER["max_lat_accel"]) * L / (v * v) / lsb + SLACK)
    got = run_cli(OVERSTEER, lsb, np.array([[v, 8000, want]]))
    assert got[0].tolist() == [want, 1] and want > 0


PARAMS = ("a", "b", "cf", "cr", "m", "max_lat_accel", "max_lat_jerk", "max_steer",
          "max_steer_rate", "cycle")


def run_limits(p: dict, lsb: float) -> subprocess.CompletedProcess:
    return subprocess.run([str(CLI)] + [repr(p[k]) for k in PARAMS] + [repr(lsb)], input="",
                          capture_output=True, text=True)


def test_refuses_bad_limits(lsb):
    proc = run_limits(dict(SEDAN, cf=110000.0), lsb)
    assert proc.returncode == 2 and "refused" in proc.stdout


@pytest.mark.parametrize("name", PARAMS + ("lsb",))
def test_refuses_each_parameter_outside_its_range(lsb, name):
    """Every parameter is checked on its own (safety_envelope.h: finite, > 0; the cornering
    stiffnesses finite < 0): each bad value alone is refused, the sedan itself is accepted."""
    assert run_limits(SEDAN, lsb).returncode == 0
    sign = -1.0 if name in ("cf", "cr") else 1.0   # the valid side
    good = lsb if name == "lsb" else SEDAN[name]
    for bad in (math.nan, sign * math.inf, -sign * math.inf, 0.0, -good):
        p = dict(SEDAN)
        if name == "lsb":
            proc = run_limits(p, bad)
        else:
            p[name] = bad
            proc = run_limits(p, lsb)
        assert proc.returncode == 2 and "refused" in proc.stdout, (name, bad)
        assert proc.stdout.split() == ["refused"] + ["0"] * 8  # and the limits zeroed


GENTLE = dict(SEDAN, max_lat_accel=0.05, max_lat_jerk=0.05)


def test_a_gentle_car_is_bounded_at_creeping_speed(lsb):
    """With small lateral limits the acceleration and jerk bounds bind even below 1 m/s (only
    v = 0 is "standing", g = +inf): the oracle on speeds in (0, 2] m/s."""
    rng = np.random.default_rng(5)
    n = 3000
    v = rng.uniform(1e-3, 2.0, n).astype(np.float32).astype(float)
    raw = rng.integers(-6000, 6001, n)
    prev = np.clip(raw + rng.integers(-60, 61, n), -6000, 6000)
    got = run_cli(GENTLE, lsb, np.stack([v, raw, prev], axis=1))
    n_jerk = 0
    for (vv, r, q), (out, flag) in zip(zip(v, raw, prev), got):
        assert out in oracle_outputs(GENTLE, lsb, vv, int(r), int(q)), (vv, r, q, out)
        _, rate, jerk = oracle_bounds(GENTLE, lsb, vv)
        n_jerk += jerk < rate
    assert n_jerk > n // 4  # the jerk bound was the tighter one for many of them


def understeer_gradient(p: dict) -> float:
    a, b, cf, cr, m = (f32(p[k]) for k in ("a", "b", "cf", "cr", "m"))
    return max(m / (a + b) * (b / -cf - a / -cr), 0.0)


@pytest.mark.parametrize("name,p", [("sedan", SEDAN), ("oversteer", OVERSTEER)])
def test_a_non_finite_speed_counts_as_infinitely_fast(lsb, name, p):
    """vx = ±inf or NaN is taken as v = +inf (safety_envelope.h): g = K⁺, so the angle bound is
    max_lat_accel·K⁺ and the step bound max_lat_jerk·cycle·K⁺; an oversteering car (K⁺ = 0)
    may then hold no angle at all."""
    k = understeer_gradient(p)
    a_raw = math.floor(min(f32(p["max_steer"]), f32(p["max_lat_accel"]) * k) / lsb + SLACK)
    s_raw = min(math.floor(f32(p["max_steer_rate"]) * f32(p["cycle"]) / lsb + SLACK) + 1,
                math.floor(f32(p["max_lat_jerk"]) * f32(p["cycle"]) * k / lsb + SLACK))
    assert (a_raw > 0) == (name == "sedan")
    for v in (math.inf, -math.inf, math.nan):
        for raw, prev in ((0, 0), (5000, 0), (-5000, 0), (3, 2), (a_raw + 50, a_raw)):
            got = run_cli(p, lsb, np.array([[v, raw, prev]]))
            want = clamp(clamp(raw, prev - s_raw, prev + s_raw), -a_raw, a_raw)
            assert got[0].tolist() == [want, int(want != raw)], (v, raw, prev)


def test_track_profile_is_the_sedan_with_a_wider_envelope():
    """tables/sedan-track.toml (the scenarios beyond ISO 11270) is tables/sedan.toml but for the
    envelope and the engage bound, so it runs with sedan.toml's table."""
    import tomllib
    sedan = tomllib.loads((REPO / "tables" / "sedan.toml").read_text())
    track = tomllib.loads((REPO / "tables" / "sedan-track.toml").read_text())
    differ = {k for k in sedan.keys() | track.keys() if sedan.get(k) != track.get(k)}
    assert differ == {"max_lat_accel", "max_lat_jerk", "engage_max_lat_error"}
    assert track["max_lat_accel"] > 6.7 and track["max_lat_jerk"] > sedan["max_lat_jerk"]
    assert sedan["max_lat_accel"] == pytest.approx(3.0 + 9.81 * 0.06, abs=1e-4)
    assert sedan["max_lat_jerk"] == 5.0
