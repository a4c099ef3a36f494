"""The safety envelope (firmware/safety/safety_envelope.h) against an independent float64
oracle of the same steady-state bicycle relation, a_y = v²·δ / (L + K·v²), on random (speed,
yaw rate, command, previous command) rows in raw STEER_ANGLE steps (the DBC's 1e-4 rad). The
measured lateral acceleration v·r decides which steps cause any: a step that lowers |v·r| is
bounded by max_steer_rate only, one that raises it by the jerk bound (an oversteering car's
kinematically, v²·δ/L); counter-steer may pass the angle bound while |v·r| is over
max_lat_accel; an oversteering car's angle is bounded by its own steady state while
L + K·v² > 0.36·L (below 0.8× its critical speed), above only by max_steer, and there no step
may raise |v·r| while it is over max_lat_accel.

The oracle derives L and K itself from the vehicle parameters and checks two things:
- the C answer is the oracle's clamp of the command (exactly, except where a bound lands within
  1e-4 of a raw step, where float32 and float64 may floor to neighbouring steps);
- whatever it answers is inside the envelope: its steady-state lateral acceleration ≤
  max_lat_accel (but for counter-steer while over the limit, and where the steady state bounds
  no angle) and a step that raises the measured |a_y| ≤ max_lat_jerk·cycle (in a_y), every step
  within max_steer_rate (+ one step for rounding) and every angle within max_steer — unless the
  previous frame itself was beyond the angle bound, where only the angle bound is required.
  "Within" allows the envelope's documented thousandth of a step (1e-7 rad) of float32 slack.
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
# speed (~29 m/s) lies inside the DBC's speed range
UNDERSTEER = dict(SEDAN, a=1.2, b=1.5, cf=-60000.0, cr=-180000.0, m=2200.0)
OVERSTEER = dict(SEDAN, a=1.8, b=1.0, cf=-150000.0, cr=-70000.0, m=1500.0, max_lat_accel=6.0,
                 max_lat_jerk=12.0, max_steer=0.5, max_steer_rate=0.8, cycle=0.02)


def steer_lsb() -> float:
    db = cantools.database.load_file(str(REPO / "dbc" / "latctl.dbc"))
    return float(db.get_message_by_name("STEERING_CMD").get_signal_by_name("STEER_ANGLE").scale)


def f32(x: float) -> float:
    return float(np.float32(x))


def run_cli(p: dict, lsb: float, rows: np.ndarray) -> np.ndarray:
    """rows of (vx, yaw rate, raw, prev) through envelope_cli; (out, clamped) per row."""
    args = [str(CLI)] + [repr(f32(p[k])) for k in ("a", "b", "cf", "cr", "m", "max_lat_accel",
                                                   "max_lat_jerk", "max_steer", "max_steer_rate",
                                                   "cycle")] + [repr(lsb)]
    text = "".join(f"{float(v)!r} {f32(y)!r} {int(r)} {int(q)}\n" for v, y, r, q in rows)
    out = subprocess.run(args, input=text, capture_output=True, text=True, check=True).stdout
    return np.array([[int(t) for t in line.split()] for line in out.splitlines()])


def wheelbase_and_gradient(p: dict) -> tuple[float, float]:
    a, b, cf, cr, m = (f32(p[k]) for k in ("a", "b", "cf", "cr", "m"))
    L = a + b
    return L, m / L * (b / -cf - a / -cr)  # understeer gradient (cornering stiffness negative)


def oracle_geom(p: dict, v: float) -> float:
    """rad of δ per m/s² of lateral acceleration that bounds the steps at speed v (float64): the
    steady state for an understeering car, the kinematic v²·δ/L for an oversteering one (its own
    gain grows without bound towards its critical speed)."""
    L, K = wheelbase_and_gradient(p)
    v = abs(v)
    if v == 0.0:
        return math.inf
    return (L + max(K, 0.0) * v * v) / (v * v)


def oracle_angle_geom(p: dict, v: float) -> float:
    """The same for the angle bound: the car's own steady state (L + K·v²)/v²."""
    L, K = wheelbase_and_gradient(p)
    v = abs(v)
    if v == 0.0:
        return math.inf
    return (L + K * v * v) / (v * v)


FRACTION = 0.36  # L + K·v² below this share of L (0.8× the critical speed): no angle bound


def steady_state_bounds_angle(p: dict, v: float) -> bool:
    L, K = wheelbase_and_gradient(p)
    return L + K * v * v > FRACTION * L


SLACK = 1e-3  # a bound within a thousandth of a step counts as that step


def oracle_bounds(p: dict, lsb: float, v: float) -> tuple[float, float, float]:
    """(angle bound, rate bound, jerk bound) in raw steps, before flooring."""
    g = oracle_geom(p, v)
    A = min(f32(p["max_steer"]), f32(p["max_lat_accel"]) * oracle_angle_geom(p, v)) \
        if steady_state_bounds_angle(p, v) else f32(p["max_steer"])
    rate = f32(p["max_steer_rate"]) * f32(p["cycle"])
    jerk = f32(p["max_lat_jerk"]) * f32(p["cycle"]) * g
    return A / lsb, rate / lsb, jerk / lsb


def measured_side(v: float, yaw_rate: float) -> int:
    """The sign of the measured lateral acceleration v·r (0 when 0 or not finite)."""
    ay = v * yaw_rate
    return 0 if not math.isfinite(ay) or ay == 0.0 else (1 if ay > 0.0 else -1)


def over_limit(p: dict, v: float, yaw_rate: float) -> set[bool]:
    """|v·r| > max_lat_accel; both answers where float32 may decide either way."""
    if measured_side(v, yaw_rate) == 0:
        return {False}
    ay, lim = abs(v * yaw_rate), f32(p["max_lat_accel"])
    return {ay * (1 - 1e-6) > lim, ay * (1 + 1e-6) > lim}


def clamp(x: int, lo: int, hi: int) -> int:
    return min(max(x, lo), hi)


def oracle_outputs(p: dict, lsb: float, v: float, yaw_rate: float, raw: int,
                   prev: int) -> set[int]:
    A, R, J = oracle_bounds(p, lsb, v)
    M = f32(p["max_steer"]) / lsb
    side = measured_side(v, yaw_rate)
    near = 1e-4  # float32 and float64 may floor a bound this close to a step differently

    def floors(x: float) -> set[int]:
        if not math.isfinite(x):
            return {10**9}
        return {max(math.floor(x + SLACK - near), 0), max(math.floor(x + SLACK + near), 0)}
    outs = set()
    for a in floors(A):
        for m in floors(M):
            for r in floors(R):
                for j in floors(J):
                    for over in over_limit(p, v, yaw_rate):
                        rate = r + 1  # one step of rounding allowance on the rate part only
                        s = min(rate, j)
                        if over and not steady_state_bounds_angle(p, v):
                            s = 0  # no model: over the limit, nothing may raise |a_y|
                        up = rate if side < 0 else s      # lowering |a_y|: the rate alone
                        down = rate if side > 0 else s
                        lo = -m if over and side > 0 else -a  # counter-steer while over
                        hi = m if over and side < 0 else a
                        outs.add(clamp(clamp(raw, prev - down, prev + up), lo, hi))
    return outs


def random_rows(rng: np.random.Generator, n: int, a_max: float) -> np.ndarray:
    v = rng.uniform(-10.0, 70.0, n).astype(np.float32).astype(float)
    v[: n // 50] = 0.0                                   # standing
    v[n // 50: n // 25] = rng.uniform(0.0, 0.5, n // 25 - n // 50)  # creeping
    # a third driving straight, the others with |v·r| spread over 0 … 2·max_lat_accel
    yaw = rng.uniform(-2.0, 2.0, n) * a_max / np.maximum(np.abs(v), 1.0)
    yaw[rng.random(n) < 1 / 3] = 0.0
    yaw = yaw.astype(np.float32).astype(float)
    raw = rng.integers(-8000, 8001, n)
    prev = np.where(rng.random(n) < 0.5, raw + rng.integers(-200, 201, n), rng.integers(-8000, 8001, n))
    prev = np.clip(prev, -8000, 8000)
    return np.stack([v, yaw, raw, prev], axis=1)


@pytest.fixture(scope="module")
def lsb() -> float:
    assert CLI.exists(), f"{CLI} not built (make build/tests/envelope_cli)"
    return steer_lsb()


@pytest.mark.parametrize("name,p", [("sedan", SEDAN), ("understeer", UNDERSTEER),
                                    ("oversteer", OVERSTEER)])
def test_envelope_matches_the_oracle_on_random_rows(lsb, name, p):
    rng = np.random.default_rng(11270 + len(name))
    a_max, j_max = f32(p["max_lat_accel"]), f32(p["max_lat_jerk"])
    rows = random_rows(rng, N_TRIPLES, a_max)
    got = run_cli(p, lsb, rows)
    assert got.shape == (N_TRIPLES, 2)
    cyc, max_steer, max_rate = f32(p["cycle"]), f32(p["max_steer"]), f32(p["max_steer_rate"])
    n_clamped = n_lowering = n_counter = 0
    for (v, yaw, raw, prev), (out, flag) in zip(rows, got):
        raw, prev = int(raw), int(prev)
        assert out in oracle_outputs(p, lsb, v, yaw, raw, prev), (v, yaw, raw, prev, out)
        assert flag == int(out != raw)
        n_clamped += flag
        g = oracle_geom(p, v)
        side = measured_side(v, yaw)
        delta = out * lsb
        tol = 1.01 * SLACK * lsb  # the documented thousandth of a step (1e-7 rad)
        assert abs(delta) <= max_steer + tol
        counter = out * side < 0 and abs(v * yaw) > a_max * (1 + 1e-6)
        g_angle = oracle_angle_geom(p, v)
        steady = steady_state_bounds_angle(p, v)
        n_counter += counter and steady and abs(delta) > a_max * g_angle
        if math.isfinite(g_angle) and steady and not counter:
            assert abs(delta) <= a_max * g_angle + tol, (v, yaw, raw, prev, out)  # a_y ≤ max
        A, _, _ = oracle_bounds(p, lsb, v)
        if abs(prev) <= math.floor(A - 1e-3):  # the previous frame was inside: step bound holds
            step = (out - prev) * lsb
            assert abs(step) <= max_rate * cyc + lsb + tol
            lowering = step * side < 0
            n_lowering += lowering and abs(step) > j_max * cyc * g
            if math.isfinite(g) and not lowering:  # jerk ≤ max_lat_jerk where it raises |a_y|
                assert abs(step) <= j_max * cyc * g + tol, (v, yaw, raw, prev, out)
                if not steady and abs(v * yaw) > a_max * (1 + 1e-6):
                    assert step * side <= 0, (v, yaw, raw, prev, out)  # over, no model: none
    # the random draw exercised both sides of the envelope and both state-aware reliefs
    assert 0.2 * N_TRIPLES < n_clamped < 0.98 * N_TRIPLES, n_clamped
    assert n_lowering > 100 and n_counter > 100, (n_lowering, n_counter)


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
        rows.append((f32(v), 0.0, raw, prev))
    got = run_cli(SEDAN, lsb, np.array(rows, dtype=float))
    assert len(rows) > 1500
    assert all(out == r[2] and flag == 0 for r, (out, flag) in zip(rows, got))


def test_sedan_figures_at_30_m_s(lsb):
    """The numbers the README quotes: at 30 m/s the sedan may hold 0.0255 rad (3.59 m/s²) and
    move 3 steps (3e-4 rad, 4.2 m/s³ of the allowed 5) per 10 ms cycle."""
    got = run_cli(SEDAN, lsb, np.array([[30.0, 0.0, 8000, 0], [30.0, 0.0, 8000, 8000],
                                        [30.0, 0.0, -8000, 0]]))
    assert got[0].tolist() == [3, 1]
    A, _, _ = oracle_bounds(SEDAN, lsb, 30.0)
    assert got[1].tolist() == [math.floor(A), 1] and math.floor(A) == 255
    assert got[2].tolist() == [-3, 1]


def test_full_lock_and_the_rate_limit_are_not_clamped_at_low_speed(lsb):
    """0.6 rad is 6000 steps and a 0.4 rad/s step 40 (+1 for rounding): a controller within
    max_steer / max_steer_rate is never clamped where they, not ISO, bind."""
    got = run_cli(SEDAN, lsb, np.array([[1.0, 0.0, 6000, 5990], [1.0, 0.0, -6000, -5960],
                                        [1.0, 0.0, 41, 0], [1.0, 0.0, 42, 0],
                                        [0.0, 0.0, 6001, 6000]]))
    assert got.tolist() == [[6000, 0], [-6000, 0], [41, 0], [41, 1], [6000, 1]]


def critical_speed(p: dict) -> float:
    L, K = wheelbase_and_gradient(p)
    return math.sqrt(L / -K)


def test_an_oversteering_car_below_its_critical_speed_is_bounded_by_its_steady_state(lsb):
    """At 0.7× the critical speed (~29 m/s here) the car's own steady state bounds the angle:
    a_y = v²·δ/(L + K·v²), tighter than the kinematic v²·δ/L by L/(L + K·v²) ≈ 2."""
    v = f32(0.7 * critical_speed(OVERSTEER))
    L, K = wheelbase_and_gradient(OVERSTEER)
    a_max = f32(OVERSTEER["max_lat_accel"])
    want = math.floor(a_max * (L + K * v * v) / (v * v) / lsb + SLACK)
    kinematic = math.floor(a_max * L / (v * v) / lsb + SLACK)
    got = run_cli(OVERSTEER, lsb, np.array([[v, 0.0, 8000, want], [v, 0.0, -8000, -want]]))
    assert got.tolist() == [[want, 1], [-want, 1]]
    assert 0 < want < 0.6 * kinematic


def test_beyond_its_critical_speed_the_measured_a_y_bounds_an_oversteering_car(lsb):
    """At 40 m/s (beyond ~29 m/s) no steady state bounds the angle: only max_steer (0.5 rad =
    5000 steps). Inside the limit (v·r = 2 m/s²) a step left keeps the kinematic jerk bound
    (12 m/s³ · 20 ms · L/v² = 4 steps); over it (8 m/s² > 6) a step that would raise |v·r| is
    refused and one that lowers it passes up to max_steer_rate (0.8 rad/s · 20 ms + 1 = 161)."""
    v, prev = 40.0, 1200
    rows = [[v, 0.05, prev + 50, prev], [v, 0.05, 4990, 4990], [v, 0.05, 5100, 4998],
            [v, 0.2, prev + 50, prev], [v, 0.2, prev - 400, prev],
            [v, -0.2, prev - 50, prev], [v, -0.2, prev + 400, prev]]
    got = run_cli(OVERSTEER, lsb, np.array(rows))
    assert got.tolist() == [[prev + 4, 1], [4990, 0], [5000, 1],
                            [prev, 1], [prev - 161, 1],
                            [prev, 1], [prev + 161, 1]]


def test_a_step_that_lowers_the_measured_a_y_is_bounded_by_the_rate_only(lsb):
    """The sedan at 30 m/s yawing left at 0.1 rad/s (3 m/s²): a step right, lowering a_y, may be
    the EPS's 41 steps (0.4 rad/s · 10 ms + 1); a step left keeps the jerk bound's 3 steps."""
    got = run_cli(SEDAN, lsb, np.array([[30.0, 0.1, 100 - 41, 100], [30.0, 0.1, 100 - 45, 100],
                                        [30.0, 0.1, 100 + 41, 100], [-30.0, -0.1, 100 - 41, 100]]))
    assert got.tolist() == [[59, 0], [59, 1], [103, 1], [59, 0]]  # reverse: v·r > 0 as well


def test_counter_steer_may_pass_the_angle_bound_while_over_the_limit(lsb):
    """At 30 m/s the sedan's angle bound is 255 steps (3.59 m/s²). Yawing left at 0.2 rad/s
    (6 m/s², over the limit) a command right of −255 passes, one left of +255 does not; at
    0.1 rad/s (3 m/s², inside) both are bounded."""
    got = run_cli(SEDAN, lsb, np.array([[30.0, 0.2, -300, -280], [30.0, 0.2, 300, 280],
                                        [30.0, 0.1, -300, -280], [30.0, -0.2, 300, 280]]))
    assert got.tolist() == [[-300, 0], [255, 1], [-255, 1], [300, 0]]


def test_a_non_finite_yaw_rate_relieves_nothing(lsb):
    """v·r NaN or infinite counts as no measured lateral acceleration: both step directions keep
    the jerk bound (3 steps at 30 m/s) and the angle bound stays."""
    for yaw in (math.nan, math.inf, -math.inf):
        got = run_cli(SEDAN, lsb, np.array([[30.0, yaw, 100 - 41, 100], [30.0, yaw, 100 + 41, 100],
                                            [30.0, yaw, -300, -255]]))
        assert got.tolist() == [[97, 1], [103, 1], [-255, 1]], yaw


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
GENTLE_OVERSTEER = dict(OVERSTEER, max_lat_accel=0.05, max_lat_jerk=0.05)


@pytest.mark.parametrize("name,p", [("sedan", GENTLE), ("oversteer", GENTLE_OVERSTEER)])
def test_a_gentle_car_is_bounded_at_creeping_speed(lsb, name, p):
    """With small lateral limits the acceleration and jerk bounds bind even below 1 m/s (only
    v = 0 is "standing", g = +inf): the oracle on speeds in (0, 2] m/s. The oversteering car's
    angle bound there is its own steady state (L + K·v²)/v², K·v²/v² = K below the kinematic
    L/v² at every speed (a few raw steps at these limits)."""
    rng = np.random.default_rng(5)
    n = 3000
    v = rng.uniform(1e-3, 2.0, n).astype(np.float32).astype(float)
    raw = rng.integers(-6000, 6001, n)
    prev = np.clip(raw + rng.integers(-60, 61, n), -6000, 6000)
    got = run_cli(p, lsb, np.stack([v, np.zeros(n), raw, prev], axis=1))
    n_jerk = n_below_kinematic = 0
    L, _ = wheelbase_and_gradient(p)
    for (vv, r, q), (out, flag) in zip(zip(v, raw, prev), got):
        assert out in oracle_outputs(p, lsb, vv, 0.0, int(r), int(q)), (vv, r, q, out)
        _, rate, jerk = oracle_bounds(p, lsb, vv)
        n_jerk += jerk < rate
        kinematic = f32(p["max_lat_accel"]) * L / (vv * vv) / lsb
        n_below_kinematic += abs(out) < math.floor(kinematic) and abs(r) >= kinematic
    assert n_jerk > n // 4  # the jerk bound was the tighter one for many of them
    if name == "oversteer":  # and the steady-state angle bound, not the kinematic one, held
        assert n_below_kinematic > 100, n_below_kinematic


def understeer_gradient(p: dict) -> float:
    return max(wheelbase_and_gradient(p)[1], 0.0)


@pytest.mark.parametrize("name,p", [("sedan", SEDAN), ("oversteer", OVERSTEER)])
def test_a_non_finite_speed_counts_as_infinitely_fast(lsb, name, p):
    """vx = ±inf or NaN is taken as v = +inf (safety_envelope.h): g = K⁺ = max(K, 0), so the angle
    bound is max_lat_accel·K⁺ and the step bound max_lat_jerk·cycle·K⁺; an oversteering car
    (K⁺ = 0) may then hold no angle at all. v·r is then not finite: no step is relieved."""
    k = understeer_gradient(p)
    a_raw = math.floor(min(f32(p["max_steer"]), f32(p["max_lat_accel"]) * k) / lsb + SLACK)
    s_raw = min(math.floor(f32(p["max_steer_rate"]) * f32(p["cycle"]) / lsb + SLACK) + 1,
                math.floor(f32(p["max_lat_jerk"]) * f32(p["cycle"]) * k / lsb + SLACK))
    assert (a_raw > 0) == (name == "sedan")
    for v, yaw in ((math.inf, 0.0), (-math.inf, 0.1), (math.nan, -0.1)):
        for raw, prev in ((0, 0), (5000, 0), (-5000, 0), (3, 2), (a_raw + 50, a_raw)):
            got = run_cli(p, lsb, np.array([[v, yaw, raw, prev]]))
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
