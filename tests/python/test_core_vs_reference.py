"""The C core (through build/bin/latctl-step) against the float64 reference (latctl.reference).

Both get exactly the same inputs: states with mm-exact positions and float32-exact angles and
speeds, the same trajectory CSV (the C and Python origin/local-point rules are the same, so the
float32 points are identical), the same gain table (the reference interpolates its rows in
float64). What is left is float32 arithmetic in the core, and the tolerances are a first-order
float32 error bound of each output, worked out per state from the magnitudes that enter it
(unit roundoff u = 2⁻²⁴; each float operation, sinf/cosf included, errs by ≤ 2u of its result):

  positions   local pose → |Δ| ≤ u·|p|; d = p − p_r → e_d, e_s:  C·u·(|p| + |p_r| + |d|)
  θ_r, e_φ    C·u·(|φ| + |θ| + |κ·e_s|) + |κ|·tol(e_s)
  ė_d         C·u·V + V·tol(e_φ)              (V = |vx| + |vy|)
  ṡ, ė_φ      ṡ·(C·u + tol(e_φ)) + ṡ/den·(|κ|·tol(e_d) + C·u);  C·u·(|φ̇| + |κ·ṡ|) + |κ|·tol(ṡ)
  K(vx)       C·u·(|K| + |ΔK_cell|·(1 + 2·vx/dv))  (the cell fraction's rounding)
  δ_f         C·u·(sum of the magnitudes of its terms) + |κ|·(b + m·vx²·a/(L·|Cr|))·tol(k3)
  δ           tol(δ_f) + Σ(|k_i|·tol(e_i) + |e_i|·tol(k_i)) + C·u·(|δ_f| + Σ|k_i·e_i|)
              + C·u·(|δ_last| + max_steer_rate·dt + max_steer) (the limits' own roundings)
with C = 8 (a 2× to 4× margin on the counted roundings). The matched index must be the
reference's, except where the two points' float64 squared distances differ by less than the
float32 error of computing them; then the rest is compared at the C's index.
"""

import io
import math
import re
import subprocess
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pytest

from latctl import lqr, paths, reference as ref, table_file, vehicle
from latctl.emulator.bicycle import BicycleModel, BicycleParams, BicycleState

ROOT = Path(__file__).resolve().parents[2]
STEP = ROOT / "build" / "bin" / "latctl-step"
TABLE = ROOT / "build" / "tables" / "sedan-lecture.bin"  # the lecture vehicle: preview 0, Q=I, R=10
SEDAN = ROOT / "tables" / "sedan-lecture.toml"
U = 2.0 ** -24
C = 8.0
DT = float(np.float32(0.01))  # latctl-step's default --dt, as the float the core gets
OUT_COLUMNS = ("delta,delta_ff,e_d,e_d_dot,e_phi,e_phi_dot,k_r,k1,k2,k3,k4,index,flags"
               .split(","))
LIMIT_BITS = ref.FLAG_ANGLE_LIMIT | ref.FLAG_RATE_LIMIT | ref.FLAG_CURV_GUARD


def require(path: Path) -> Path:
    if not path.exists():
        pytest.fail(f"{path.relative_to(ROOT)} is missing: run `make` first")
    return path


def vehicle_variant(tmp_path: Path, template: Path = SEDAN, **values) -> Path:
    """A vehicle file (the lecture's unless `template` says) with some controller keys
    replaced (the table still matches: none of these enter the gains)."""
    text = template.read_text()
    for key, v in values.items():
        literal = f'"{v}"' if isinstance(v, str) else repr(v)
        text, n = re.subn(rf"(?m)^{key}\s*=\s*\S+", f"{key} = {literal}", text)
        assert n == 1, key
    path = tmp_path / ("vehicle-" + "-".join(f"{k}{v}" for k, v in values.items()) + ".toml")
    path.write_text(text)
    return path


def write_traj(path: Path, map_points: np.ndarray) -> None:
    with open(path, "w") as f:
        f.write("x,y,theta,kappa\n")
        for row in map_points:
            f.write(",".join(f"{v:.17g}" for v in row) + "\n")


def states_csv(states: list[ref.State]) -> str:
    """%.3f of whole mm parses back to the same mm; %.9g round-trips every float32."""
    lines = ["x,y,phi,vx,vy,yaw_rate"]
    for s in states:
        lines.append(f"{s.x_mm / 1000:.3f},{s.y_mm / 1000:.3f},{s.phi:.9g},{s.vx:.9g},"
                     f"{s.vy:.9g},{s.yaw_rate:.9g}")
    return "\n".join(lines) + "\n"


def run_step(vehicle_toml: Path, traj_csv: Path, states: list[ref.State],
             independent: bool) -> np.ndarray:
    cmd = [str(require(STEP)), "--vehicle", str(vehicle_toml), "--table", str(require(TABLE)),
           "--traj", str(traj_csv)] + (["--independent"] if independent else [])
    out = subprocess.run(cmd, input=states_csv(states), capture_output=True, text=True)
    assert out.returncode == 0, out.stderr
    header, *_ = out.stdout.splitlines()
    assert header.split(",") == OUT_COLUMNS
    rows = np.loadtxt(io.StringIO(out.stdout), delimiter=",", skiprows=1, ndmin=2)
    assert len(rows) == len(states)
    return rows


# ---------------------------------------------------------------- tolerances (see docstring)

@dataclass
class Tol:
    e: np.ndarray
    k: np.ndarray
    ff: float
    delta: float
    d2: float  # squared distance to the matched point


def tolerances(r: ref.Result, st: ref.State, vf: vehicle.VehicleFile, traj: ref.Trajectory,
               table: table_file.Table, last_delta: float) -> Tol:
    px, py, pphi = r.pred
    xr, yr, th, kap = traj.points[r.match_index]
    kap = abs(kap)
    vx, vy, yr_ = st.vx, st.vy, st.yaw_rate
    V = abs(vx) + abs(vy)
    x0 = (st.x_mm - traj.origin_x_mm) / 1000.0
    y0 = (st.y_mm - traj.origin_y_mm) / 1000.0
    mag = abs(x0) + abs(y0) + abs(px - x0) + abs(py - y0) + abs(xr) + abs(yr)
    d = abs(px - xr) + abs(py - yr)
    e_d, _, _, _ = r.e
    t_ed = C * U * (mag + d)
    t_es = t_ed
    t_th = C * U * (abs(th) + kap * abs(r.e_s)) + kap * t_es
    t_ephi = C * U * (abs(pphi) + abs(th) + kap * abs(r.e_s)) + t_th
    t_eddot = C * U * V + V * t_ephi
    den = max(1.0 - kap * abs(e_d) * np.sign(traj.points[r.match_index, 3] * e_d), ref.MIN_DENOM)
    sdot = V / den
    t_sdot = sdot * (C * U + t_ephi) + sdot / den * (kap * t_ed + C * U)
    t_ephidot = C * U * (abs(yr_) + kap * sdot) + kap * t_sdot
    t_e = np.array([t_ed, t_eddot, t_ephi, t_ephidot])
    # K: the cell the lookup used and its gain step
    v = min(max(vx, table.v_min), table.v_max) if math.isfinite(vx) else table.v_min
    seg = [s for s in table.segments if v >= s.v0] or [table.segments[0]]
    seg = seg[-1]
    cell = min(int(max((v - seg.v0) / seg.dv, 0.0)), seg.n_points - 2)
    lo, hi = table.rows[seg.first_row + cell], table.rows[seg.first_row + cell + 1]
    t_k = C * U * (np.abs(r.k) + np.abs(hi - lo) * (1 + 2 * abs(v) / seg.dv))
    ch = vf.chassis
    L = ch.a + ch.b
    k3 = abs(r.k[2])
    mv2 = ch.m * vx * vx / L
    terms = kap * (L + ch.b * k3 + mv2 * (ch.b / abs(ch.cf) + ch.a / abs(ch.cr) * (1 + k3)))
    t_ff = C * U * terms + kap * (ch.b + mv2 * ch.a / abs(ch.cr)) * t_k[2]
    fb = np.abs(r.k * r.e)
    t_delta = (t_ff + float(np.abs(r.k) @ t_e + np.abs(r.e) @ t_k)
               + C * U * (abs(r.delta_ff) + fb.sum())
               + C * U * (abs(last_delta) + vf.max_steer_rate * DT + vf.max_steer))
    t_d2 = C * U * (2 * d * (mag + d) + d * d)
    return Tol(t_e, t_k, t_ff, t_delta, t_d2)


@dataclass
class Worst:
    """Largest |C − reference| per output, and largest ratio to its tolerance."""

    abs_err: dict
    ratio: dict
    index_ties: int = 0
    rows: int = 0

    @classmethod
    def new(cls) -> "Worst":
        names = ["delta", "delta_ff", "e_d", "e_d_dot", "e_phi", "e_phi_dot", "k"]
        return cls({n: 0.0 for n in names}, {n: 0.0 for n in names})

    def add(self, name: str, err: float, tol: float) -> None:
        self.abs_err[name] = max(self.abs_err[name], err)
        self.ratio[name] = max(self.ratio[name], err / tol if tol > 0 else (math.inf if err else 0))

    def report(self, title: str) -> str:
        parts = [f"{n} {self.abs_err[n]:.2e} ({self.ratio[n]:.2f} of tol)" for n in self.abs_err]
        return f"{title}: {self.rows} rows, {self.index_ties} float32 ties; worst " + \
            ", ".join(parts)


def compare(c_rows: np.ndarray, states: list[ref.State], vf, traj, table, independent: bool,
            worst: Worst) -> None:
    """Every C row against the reference, with the tolerances above; raises on the first
    violation with the row and both results."""
    gain = table.gain_at
    last = 0.0
    for n, (row, st) in enumerate(zip(c_rows, states)):
        if independent:
            last = 0.0
        ctx = ref.Context(last_delta=last)
        r = ref.cycle(ctx, vf, gain, traj, st, DT)
        c_delta, c_ff = row[0], row[1]
        c_e, c_kr, c_k = row[2:6], row[6], row[7:11]
        c_index, c_flags = int(row[11]), int(row[12])
        where = f"row {n}: state {st}\nC   {row.tolist()}\nref {r}"
        if r.flags == ref.FLAG_BAD_INPUT:  # rejected before any computation
            assert c_flags == ref.FLAG_BAD_INPUT and c_delta == last, where
            assert np.all(row[1:11] == 0), where
            last = c_delta
            continue
        if c_index != r.match_index:
            d2 = ref.squared_distances(traj.points, *r.pred[:2])
            tol = tolerances(r, st, vf, traj, table, last)
            assert abs(d2[c_index] - d2[r.match_index]) <= tol.d2, \
                f"{where}\nindex {c_index} is {d2[c_index] - d2[r.match_index]:.3e} m² " \
                f"farther than {r.match_index} (float32 allows {tol.d2:.3e})"
            worst.index_ties += 1
            r = ref.cycle(ref.Context(last_delta=last), vf, gain, traj, st, DT,
                          force_index=c_index)
        tol = tolerances(r, st, vf, traj, table, last)
        mask = ~(ref.FLAG_FULL_SEARCH | LIMIT_BITS)
        assert c_flags & mask == r.flags & mask, where
        if independent:
            assert c_flags & ref.FLAG_FULL_SEARCH, where
        assert np.float32(c_kr) == np.float32(r.k_r), where
        for i, name in enumerate(["e_d", "e_d_dot", "e_phi", "e_phi_dot"]):
            err = abs(c_e[i] - r.e[i])
            if name == "e_phi" and err > math.pi:  # ±π is one angle
                err = abs(err - 2 * math.pi)
            assert err <= tol.e[i], f"{where}\n{name}: |Δ| {err:.3e} > {tol.e[i]:.3e}"
            worst.add(name, err, tol.e[i])
        kerr = np.abs(c_k - r.k)
        assert np.all(kerr <= tol.k), f"{where}\nK: |Δ| {kerr} > {tol.k}"
        worst.abs_err["k"] = max(worst.abs_err["k"], float(np.max(kerr)))
        worst.ratio["k"] = max(worst.ratio["k"], float(np.max(kerr / tol.k)))
        err = abs(c_ff - r.delta_ff)
        assert err <= tol.ff, f"{where}\nδ_f: |Δ| {err:.3e} > {tol.ff:.3e}"
        worst.add("delta_ff", err, tol.ff)
        err = abs(c_delta - r.delta)
        assert err <= tol.delta, f"{where}\nδ: |Δ| {err:.3e} > {tol.delta:.3e}"
        worst.add("delta", err, tol.delta)
        # a limit or guard flag may differ only where the reference sits on its boundary
        for bit in (ref.FLAG_ANGLE_LIMIT, ref.FLAG_RATE_LIMIT):
            if (c_flags ^ r.flags) & bit:
                bound = vf.max_steer if bit == ref.FLAG_ANGLE_LIMIT else \
                    vf.max_steer_rate * DT
                edge = abs(abs(r.delta_unlimited - (0 if bit == ref.FLAG_ANGLE_LIMIT
                                                    else last)) - bound)
                assert edge <= tol.delta, f"{where}\nflag {bit} differs {edge:.3e} from edge"
        if (c_flags ^ r.flags) & ref.FLAG_CURV_GUARD:
            den = 1.0 - traj.points[r.match_index, 3] * r.e[0]
            assert abs(den - ref.MIN_DENOM) <= abs(traj.points[r.match_index, 3]) * tol.e[0] \
                + C * U, f"{where}\ncurvature guard differs {den - ref.MIN_DENOM:.3e} from edge"
        worst.rows += 1
        last = c_delta  # the C's output is its ctx.last_delta (held rows repeat it)


# ---------------------------------------------------------------- randomised independent states

def shapes(rng: np.random.Generator) -> dict[str, np.ndarray]:
    """Map-frame (x, y, θ, κ) point arrays of several shapes, some at UTM-sized coordinates."""
    noisy = paths.highway_double_lane_change(25.0, 2.5, ds=0.5).moved(
        123456.789, -654321.123, 2.0).as_array()
    noisy[:, 0:2] += rng.normal(0.0, 0.02, (len(noisy), 2))
    noisy[:, 2] = np.angle(np.exp(1j * (noisy[:, 2] + rng.normal(0.0, 0.01, len(noisy)))))
    noisy[:, 3] += rng.normal(0.0, 5e-4, len(noisy))
    return {
        "straight": paths.straight(150.0, 0.5).moved(500000.3, 200000.7, 0.7).as_array(),
        "circle": paths.circle(25.0, 0.5, turns=0.95).moved(-300000.0, 1000000.0,
                                                             -1.0).as_array(),
        "lane-change": paths.iso_double_lane_change(0.5).moved(0.0, 0.0, -2.5).as_array(),
        "noisy": noisy,
        "sparse": paths.s_curve(30.0, ds=4.0).moved(500000.0, 500000.0, 3.0).as_array(),
        "tight-circle": paths.circle(6.0, 0.25, turns=0.9).moved(1000.0, -2000.0,
                                                                 0.0).as_array(),
    }


def random_states(rng: np.random.Generator, mp: np.ndarray, n: int, inner: float) -> list:
    """n states around the path: across ±3 m (up to `inner` m towards the centre of curvature),
    a few beyond the ends, headings ±0.25 rad (some a whole turn off), speeds from reverse to
    above the table range, a few non-finite inputs."""
    ds = float(np.median(np.hypot(np.diff(mp[:, 0]), np.diff(mp[:, 1]))))
    out = []
    for _ in range(n):
        i = int(rng.integers(0, len(mp)))
        along = rng.uniform(-0.7, 0.7) * ds
        if rng.random() < 0.08:
            i = 0 if rng.random() < 0.5 else len(mp) - 1
            along = (-1 if i == 0 else 1) * rng.uniform(0.0, 10.0)
        side = np.sign(mp[i, 3]) if mp[i, 3] != 0 else 1.0
        lateral = side * rng.uniform(-3.0, inner)
        x0, y0, th = mp[i, 0], mp[i, 1], mp[i, 2]
        x = x0 + along * math.cos(th) - lateral * math.sin(th)
        y = y0 + along * math.sin(th) + lateral * math.cos(th)
        phi = th + rng.normal(0.0, 0.25) + (2 * math.pi * rng.choice([-1, 1])
                                            if rng.random() < 0.1 else 0.0)
        u = rng.random()
        vx = (rng.uniform(-5.0, 0.0) if u < 0.04 else rng.uniform(0.0, 0.3) if u < 0.08
              else rng.uniform(50.0, 60.0) if u < 0.12 else rng.uniform(0.3, 50.0))
        vals = [phi, vx, rng.normal(0.0, 0.4), rng.normal(0.0, 0.3)]
        if rng.random() < 0.01:
            vals[int(rng.integers(0, 4))] = float("nan")
        out.append(ref.quantise_state(x, y, *vals))
    return out


@pytest.mark.parametrize("preview,theta_ref", [(0.0, "seed"), (0.25, "apollo")])
def test_core_matches_reference_on_random_states(tmp_path, preview, theta_ref, capsys):
    # no limits in the way: the angle limit is wide and the rate limit allows any step, so δ
    # is compared as computed (the limits have their own test below)
    veh = vehicle_variant(tmp_path, max_steer=1.5, max_steer_rate=1000.0,
                          preview_time=preview, theta_ref=theta_ref)
    vf = vehicle.load(veh)
    table = table_file.load(require(TABLE))
    rng = np.random.default_rng(7 if theta_ref == "seed" else 8)
    worst = Worst.new()
    for name, mp in shapes(rng).items():
        inner = 5.9 if name == "tight-circle" else 3.0  # 1 − κ·e_d down to 0.02: guard
        states = random_states(rng, mp, 1000, inner)
        csv = tmp_path / f"{name}.csv"
        write_traj(csv, mp)
        traj = ref.Trajectory.from_map(mp)
        rows = run_step(veh, csv, states, independent=True)
        compare(rows, states, vf, traj, table, True, worst)
    with capsys.disabled():
        print("\n" + worst.report(f"independent, preview {preview}, {theta_ref}"))
    assert worst.rows >= 5900  # 6 shapes × 1000, less the non-finite rows


def test_limits_from_a_fresh_start(tmp_path):
    """With the sedan's real limits every fresh start is rate-limited from δ = 0, and big
    errors hit the angle limit first: both flags and values as the reference."""
    vf = vehicle.load(SEDAN)
    table = table_file.load(require(TABLE))
    rng = np.random.default_rng(11)
    mp = paths.iso_double_lane_change(0.5).as_array()
    states = random_states(rng, mp, 1000, 3.0)
    csv = tmp_path / "dlc.csv"
    write_traj(csv, mp)
    rows = run_step(SEDAN, csv, states, independent=True)
    worst = Worst.new()
    compare(rows, states, vf, ref.Trajectory.from_map(mp), table, True, worst)
    flags = rows[:, 12].astype(int)
    assert np.count_nonzero(flags & ref.FLAG_RATE_LIMIT) > 500
    assert np.count_nonzero(flags & ref.FLAG_ANGLE_LIMIT) > 10


def test_tie_goes_to_the_lowest_index(tmp_path):
    """Vehicles exactly half-way between two points (exact in float32 and float64): the core
    must take the lower index, as the reference does."""
    mp = paths.straight(20.0, 0.5).as_array()  # local points k·0.5 exactly
    csv = tmp_path / "straight.csv"
    write_traj(csv, mp)
    states = [ref.quantise_state(0.25 + 0.5 * k, (-1) ** k * 0.75, 0.0, 5.0, 0.0, 0.0)
              for k in range(39)]
    rows = run_step(SEDAN, csv, states, independent=True)
    np.testing.assert_array_equal(rows[:, 11], np.arange(39))


# ---------------------------------------------------------------- sequential drives

def drive(mp: np.ndarray, speed_profile, seconds: float, offset: float, vf_path: Path,
          pose_noise: float, seed: int) -> list[ref.State]:
    """States of the emulator's bicycle steered by the reference around the path, starting
    `offset` m to the left; positions reported with Gaussian noise of `pose_noise` m."""
    vf = vehicle.load(vf_path)
    traj = ref.Trajectory.from_map(mp)
    rng = np.random.default_rng(seed)
    x0, y0, th0 = mp[0, 0], mp[0, 1], mp[0, 2]
    plant = BicycleModel(BicycleParams.from_vehicle_file(vf_path),
                         BicycleState(x0 - offset * math.sin(th0), y0 + offset * math.cos(th0),
                                      th0 + 0.05, speed_profile(0.0), 0.0, 0.0))
    gains = {}

    def gain(v):
        key = round(max(v, vf.v_min), 2)
        if key not in gains:
            gains[key] = lqr.gain(vf.chassis, vf.q, vf.r, key)
        return gains[key]

    ctx = ref.Context()
    states = []
    for k in range(int(seconds / DT)):
        s = plant.state
        v = speed_profile(k * DT)
        st = ref.quantise_state(s.x_m + rng.normal(0, pose_noise),
                                s.y_m + rng.normal(0, pose_noise), s.phi_rad, v, s.vy_m_s,
                                s.yaw_rate_rad_s)
        states.append(st)
        r = ref.cycle(ctx, vf, gain, traj, st, DT)
        for _ in range(5):
            plant.step(DT / 5, r.delta, v)
    return states


DRIVES = {
    # name: (path, speed profile, seconds, start offset, pose noise)
    "iso-dlc-from-standstill": (paths.iso_double_lane_change(0.5).moved(500000.0, 200000.0, 1.0),
                                lambda t: min(0.0 + 2.0 * t, 12.0), 14.0, 1.0, 0.0),
    "highway-dlc-noisy-pose": (paths.highway_double_lane_change(30.0, 2.0, ds=0.5)
                               .moved(-123456.0, 654321.0, -2.8),
                               lambda t: 30.0, 12.0, 0.5, 0.03),
    "s-curve-sparse": (paths.s_curve(40.0, ds=3.0).moved(250000.0, -250000.0, 2.5),
                       lambda t: 10.0 + 0.5 * math.sin(t), 13.0, -0.8, 0.01),
}


@pytest.mark.parametrize("name", DRIVES)
def test_sequential_drive_windowed_search_and_limits(tmp_path, name, capsys):
    path, profile, seconds, offset, noise = DRIVES[name]
    mp = path.as_array()
    veh = vehicle_variant(tmp_path, preview_time=0.1)
    states = drive(mp, profile, seconds, offset, veh, noise, seed=len(name))
    csv = tmp_path / "path.csv"
    write_traj(csv, mp)
    rows = run_step(veh, csv, states, independent=False)
    worst = Worst.new()
    compare(rows, states, vehicle.load(veh), ref.Trajectory.from_map(mp),
            table_file.load(require(TABLE)), False, worst)
    flags = rows[:, 12].astype(int)
    # Matched to a path end (standing at the first point), every cycle is a full search by
    # design (the core trusts no window minimum on an end: a lap may continue at the other end).
    index = rows[:, 11].astype(int)
    at_end = (index == 0) | (index == len(mp) - 1)
    full = np.count_nonzero(((flags & ref.FLAG_FULL_SEARCH) != 0) & ~at_end)
    limited = np.count_nonzero(flags & ref.FLAG_RATE_LIMIT)
    held = np.count_nonzero(flags & ref.HOLD_FLAGS)
    with capsys.disabled():
        print("\n" + worst.report(f"sequential {name}") +
              f"; full searches {full}, rate-limited {limited}, held {held}")
    assert full <= 0.02 * len(rows)  # the window answered almost every cycle
    assert limited > 0  # the start offset needs the limit


# ---------------------------------------------------------------- the dare-actuator cycle
#
# Tables made by the test itself (augmented_tables: scipy's DARE of the spec's augmented model,
# written in format v2), the C through build/bin/latq-compare (its float-core columns; it takes
# the caller's per-cycle blend, measured angle and hold as extra CSV columns), the reference
# (latctl.reference.cycle) driven in lock-step on its own context: history and estimate must
# evolve alike. Per row the bound is the float32 error of that cycle's own arithmetic (C·u of
# every magnitude that enters, as above) plus what the carried state already differs by (the
# history and the estimate the two cores hold, measured on the previous rows) through the gains
# that read it: a difference may be carried, never amplified beyond the law's own linear map.

import copy  # noqa: E402

import augmented_tables as at  # noqa: E402

COMPARE = ROOT / "build" / "bin" / "latq-compare"
AUG_COLUMNS = ("delta,delta_ff,e_d,e_d_dot,e_phi,e_phi_dot,k_r,k1,k2,k3,k4,index,flags,"
               "delta_unlimited,preview_index,act_pred,act_delta,n_gains").split(",") + \
    [f"k{i}" for i in range(5, 22)]
SEDAN_V2 = ROOT / "tables" / "sedan.toml"


def run_compare(vehicle_toml: Path, table: Path, traj_csv: Path, rows: list[tuple],
                independent: bool = False) -> dict:
    """rows: (state, blend, measured or nan, hold or nan); the float core's columns by name."""
    lines = ["x,y,phi,vx,vy,yaw_rate,blend,measured,hold"]
    for st, blend, measured, hold in rows:
        lines.append(f"{st.x_mm / 1000:.3f},{st.y_mm / 1000:.3f},{st.phi:.9g},{st.vx:.9g},"
                     f"{st.vy:.9g},{st.yaw_rate:.9g},{blend:.9g},{measured:.9g},{hold:.9g}")
    cmd = [str(require(COMPARE)), "--vehicle", str(vehicle_toml), "--table", str(table),
           "--traj", str(traj_csv)] + (["--independent"] if independent else [])
    out = subprocess.run(cmd, input="\n".join(lines) + "\n", capture_output=True, text=True)
    assert out.returncode == 0, out.stderr
    header = out.stdout.splitlines()[0].split(",")
    assert header[:len(AUG_COLUMNS)] == AUG_COLUMNS
    data = np.loadtxt(io.StringIO(out.stdout), delimiter=",", skiprows=1, ndmin=2)
    assert len(data) == len(rows)
    return {name: data[:, i] for i, name in enumerate(header)}


@dataclass
class AugWorst:
    abs_err: dict
    ratio: dict
    rows: int = 0
    ties: int = 0
    rate_limited: int = 0
    clamped: int = 0  # |e_d| beyond the feedback clamp
    measured: int = 0

    @classmethod
    def new(cls) -> "AugWorst":
        names = ["delta", "delta_unlimited", "delta_ff", "act_pred", "k", "e"]
        return cls({n: 0.0 for n in names}, {n: 0.0 for n in names})

    def add(self, name: str, err: float, tol: float) -> None:
        assert err <= tol, f"{name}: |C − reference| {err:.3e} > bound {tol:.3e}"
        self.abs_err[name] = max(self.abs_err[name], err)
        self.ratio[name] = max(self.ratio[name], err / tol if tol > 0 else 0.0)

    def report(self, title: str) -> str:
        parts = [f"{n} {self.abs_err[n]:.2e} ({self.ratio[n]:.2f} of bound)" for n in self.abs_err]
        return (f"{title}: {self.rows} rows ({self.rate_limited} rate-limited, {self.clamped} "
                f"e_d-clamped, {self.measured} measured), {self.ties} float32 ties; worst "
                + ", ".join(parts))


def _e_tolerance(r: ref.Result, st: ref.State, traj: ref.Trajectory) -> np.ndarray:
    """The first-order float32 bound of the errors, as tolerances() above."""
    px, py, pphi = r.pred
    xr, yr, th, kap = traj.points[r.match_index]
    kap = abs(kap)
    V = abs(st.vx) + abs(st.vy)
    x0 = (st.x_mm - traj.origin_x_mm) / 1000.0
    y0 = (st.y_mm - traj.origin_y_mm) / 1000.0
    mag = abs(x0) + abs(y0) + abs(px - x0) + abs(py - y0) + abs(xr) + abs(yr)
    d = abs(px - xr) + abs(py - yr)
    t_ed = C * U * (mag + d)
    t_th = C * U * (abs(th) + kap * abs(r.e_s)) + kap * t_ed
    t_ephi = C * U * (abs(pphi) + abs(th) + kap * abs(r.e_s)) + t_th
    t_eddot = C * U * V + V * t_ephi
    den = max(1.0 - traj.points[r.match_index, 3] * r.e[0], ref.MIN_DENOM)
    sdot = V / den
    t_sdot = sdot * (C * U + t_ephi) + sdot / den * (kap * t_ed + C * U)
    t_ephidot = C * U * (abs(st.yaw_rate) + kap * sdot) + kap * t_sdot
    return np.array([t_ed, t_eddot, t_ephi, t_ephidot])


def compare_augmented(cols: dict, rows: list[tuple], vf, table: at.Table, traj: ref.Trajectory,
                      independent: bool, worst: AugWorst) -> None:
    """Every C row against the reference run on its own context (see the section comment)."""
    ctx = ref.Context()
    sent = [0.0] * ref.MAX_DELAY_STATES  # |C − reference| of the commands in the history
    t_pred = 0.0  # bound of |C − reference| of the estimate predicted for this cycle
    for n, (st, blend, measured, hold) in enumerate(rows):
        if independent:
            ctx, sent, t_pred = ref.Context(), [0.0] * ref.MAX_DELAY_STATES, 0.0
        if not math.isnan(hold):
            ref.hold(ctx, float(np.float32(hold)))
            sent, t_pred = [0.0] * ref.MAX_DELAY_STATES, 0.0
        ctx.blend = blend
        ctx.measured = None if math.isnan(measured) else float(np.float32(measured))
        c = {k: v[n] for k, v in cols.items()}
        where = f"row {n}: {st}, blend {blend}, measured {measured}, hold {hold}\nC {c}"
        before = copy.deepcopy(ctx)
        r = ref.cycle(ctx, vf, table.gain_at, traj, st, DT)
        if r.flags == ref.FLAG_BAD_INPUT:  # refused before anything ran: nothing changes
            assert int(c["flags"]) == ref.FLAG_BAD_INPUT, where
            continue
        # the prediction made last cycle, and δ̂ (it, or the measured angle both were given)
        worst.add("act_pred", abs(c["act_pred"] - r.act_pred), t_pred + C * U * abs(r.act_pred))
        d_act = abs(c["act_delta"] - r.act_delta)
        assert d_act <= t_pred + C * U * abs(r.act_delta), where
        if int(c["index"]) != r.match_index or int(c["preview_index"]) != r.preview_index:
            # the C's float32 search or walk sat on the other side of a boundary: allowed only
            # within rounding; then the rest is compared at the C's points
            d2 = ref.squared_distances(traj.points, *r.pred[:2])
            assert abs(d2[int(c["index"])] - d2[r.match_index]) <= \
                1e-5 * (1.0 + d2[r.match_index]), where
            j = int(c["preview_index"])
            target = st.vx * (vf.actuator_delay + vf.actuator_lag) + ref.response_lead(vf, st.vx)
            walk = np.concatenate([[0.0], np.cumsum(np.hypot(
                np.diff(traj.points[int(c["index"]):, 0]), np.diff(traj.points[int(c["index"]):, 1])))])
            k = j - int(c["index"])
            assert j == len(traj.points) - 1 or abs(walk[k] - target) <= 1e-5 * (1 + target) \
                or (k > 0 and abs(walk[k - 1] - target) <= 1e-5 * (1 + target)), where
            ctx = copy.deepcopy(before)
            r = ref.cycle(ctx, vf, table.gain_at, traj, st, DT, force_index=int(c["index"]),
                          force_preview=j)
            worst.ties += 1
        mask = ~(ref.FLAG_FULL_SEARCH | ref.FLAG_ANGLE_LIMIT | ref.FLAG_RATE_LIMIT)
        assert int(c["flags"]) & mask == r.flags & mask, where
        assert int(c["n_gains"]) == len(r.k), where
        ck = np.array([c[f"k{i}"] for i in range(1, len(r.k) + 1)])
        t_k = C * U * (np.abs(r.k) + np.max(np.abs(np.diff(table.rows, axis=0)), axis=0) *
                       (1 + 2 * abs(st.vx) / table.dv))
        i = int(np.argmax(np.abs(ck - r.k) / t_k))
        worst.add("k", abs(ck[i] - r.k[i]), t_k[i])
        t_e = _e_tolerance(r, st, traj)
        de = np.abs(np.array([c["e_d"], c["e_d_dot"], c["e_phi"], c["e_phi_dot"]]) - r.e)
        de[2] = min(de[2], abs(de[2] - 2 * math.pi))
        i = int(np.argmax(de / t_e))
        worst.add("e", de[i], t_e[i])
        # δ_ss = κ_ff·[L − (m·vx²/L)·(b/cf − a/cr)]: a handful of float32 roundings of terms
        # that may nearly cancel, so bounded by their magnitudes
        ch = vf.chassis
        L = ch.a + ch.b
        t_ff = C * U * 2 * abs(traj.points[r.preview_index, 3]) * (
            L + ch.m * st.vx ** 2 / L * (ch.b / abs(ch.cf) + ch.a / abs(ch.cr)))
        worst.add("delta_ff", abs(c["delta_ff"] - r.delta_ff), t_ff)
        # Δu = −K·x̃: the rounding of each term, its inputs' bounds, and the carried state
        alpha = min(max(blend, 0.0), 1.0)
        emax = vf.max_feedback_lat_error
        x_e = np.array([min(max(r.e[0], -emax), emax), r.e[1], r.e[2] - r.e_phi_ss,
                        r.e[3]]) * alpha
        nd = len(r.k) - 5
        x_a = np.concatenate([[r.act_delta], before.hist[:nd]]) - r.delta_ff
        t_xe = alpha * t_e + C * U * (np.abs(x_e) + [0, 0, abs(r.e_phi_ss), 0])
        t_xa = np.concatenate([[d_act], sent[:nd]]) + t_ff + C * U * (np.abs(x_a) + abs(r.delta_ff))
        x, t_x = np.concatenate([x_e, x_a]), np.concatenate([t_xe, t_xa])
        t_du = float(np.abs(r.k) @ t_x + np.abs(x) @ t_k + C * U * np.abs(r.k * x).sum())
        t_delta = t_du + sent[0] + C * U * (abs(before.last_delta) + vf.max_steer_rate * DT +
                                             vf.max_steer)
        worst.add("delta_unlimited", abs(c["delta_unlimited"] - r.delta_unlimited), t_delta)
        if (int(c["flags"]) ^ r.flags) & (ref.FLAG_ANGLE_LIMIT | ref.FLAG_RATE_LIMIT):
            # a limit acted in one and not the other: only where Δu or u sits on its edge
            du = r.delta_unlimited - before.last_delta
            edge = min(abs(abs(du) - vf.max_steer_rate * DT), abs(abs(r.delta) - vf.max_steer))
            assert edge <= t_delta, f"{where}\na limit flag differs {edge:.3e} from its edge"
        err = abs(c["delta"] - r.delta)
        worst.add("delta", err, t_delta)
        sent = [err] + sent[:-1]
        # next cycle's estimate φ·δ̂ + g0·u[k−m] + g1·u[k−m−1] (φ + g0 + g1 = 1, float32
        # coefficients): at most the largest difference it reads, plus its own roundings
        values = [abs(r.act_delta), abs(r.delta)] + [abs(h) for h in before.hist]
        t_pred = max([d_act] + sent) + C * U * 3 * max(values)
        worst.rows += 1
        worst.rate_limited += bool(r.flags & ref.FLAG_RATE_LIMIT)
        worst.clamped += abs(r.e[0]) > emax and alpha > 0
        worst.measured += before.measured is not None


AUG_VEHICLES = {
    # name: (vehicle with its EPS, controller keys)
    "sedan-30ms": (at.Vehicle(1.015, 1.895, -110000.0, -110000.0, 1412.0, 1536.7, 0.03, 0.1),
                   dict(preview_time=0.0, theta_ref="seed")),
    "light-35ms-arc-preview": (at.Vehicle(1.156, 1.423, -129700.0, -105400.0, 1093.0, 1792.0,
                                          0.035, 0.15), dict(preview_time=0.08, theta_ref="seed")),
    "heavy-160ms-fast-eps": (at.Vehicle(1.6, 1.2, -180000.0, -70000.0, 2400.0, 4300.0, 0.16,
                                        0.005), dict(preview_time=0.0, theta_ref="apollo")),
    "no-delay-slow-eps": (at.Vehicle(1.3, 1.5, -65000.0, -150000.0, 1700.0, 2500.0, 0.0, 2.0),
                          dict(preview_time=0.0, theta_ref="seed")),
    "sub-period-delay": (at.Vehicle(1.2, 1.6, -90000.0, -95000.0, 1500.0, 2200.0, 0.004, 0.05),
                         dict(preview_time=0.03, theta_ref="seed")),
}
AUG_LIMITS = dict(max_steer=0.6, max_steer_rate=0.4, engage_speed=0.3, max_feedback_lat_error=0.3)


def augmented_setup(tmp_path: Path, name: str):
    v, keys = AUG_VEHICLES[name]
    ts = 0.01
    table_path = tmp_path / f"{name}.bin"
    table = at.write(table_path, v, ts, [1.0, 0.0, 1.0, 0.0], 0.1)
    toml = at.vehicle_toml(SEDAN_V2, tmp_path / f"{name}.toml", v, ts, **keys, **AUG_LIMITS)
    vf = at.controller_view(v, ts, **keys, **AUG_LIMITS)
    return toml, table_path, table, vf


def caller_inputs(states: list[ref.State], rng: np.random.Generator, seq: int) -> list[tuple]:
    """What an app would set per cycle: the engage blend ramping in over the first second of
    each `seq`-cycle stretch, a measured angle on some cycles, a hold (not steering) now and
    then at the angle the wheel is at."""
    out = []
    for k, st in enumerate(states):
        phase = k % seq
        blend = min(phase / 100.0, 1.0) if rng.random() > 0.02 else rng.uniform(-0.5, 1.5)
        measured = rng.normal(0.0, 0.05) if rng.random() < 0.15 else math.nan
        hold = rng.normal(0.0, 0.1) if phase == 0 or rng.random() < 0.005 else math.nan
        out.append((st, blend, measured, hold))
    return out


AUG_PATHS = {
    "circle60": lambda: paths.circle(60.0, 0.5, turns=0.9),
    "iso-dlc": lambda: paths.iso_double_lane_change(0.5),
    "s-curve": lambda: paths.s_curve(30.0, ds=1.0),
    "highway-dlc": lambda: paths.highway_double_lane_change(30.0, 2.5, ds=0.5),
}


@pytest.mark.parametrize("name", sorted(AUG_VEHICLES))
def test_dare_actuator_core_matches_reference(tmp_path, name, capsys):
    """Multi-cycle drives (history and estimate carried) and independent random states, over
    four paths far from the map origin, five vehicle/EPS designs (delay 0 … 160 ms, lag 5 ms …
    2 s, a sub-period delay, arc prediction on and off, both θ_r modes)."""
    from latctl import fixed_vectors as fv

    toml, table_path, table, vf = augmented_setup(tmp_path, name)
    rng = np.random.default_rng(zlib_seed(name))
    worst = AugWorst.new()
    for pname, make in AUG_PATHS.items():
        mp = fv.far_away(make())
        traj_csv = tmp_path / f"{pname}.csv"
        write_traj(traj_csv, mp)
        traj = ref.Trajectory.from_map(mp)
        drive_rows = caller_inputs([s for _ in range(2) for s in fv.drive_states(mp, rng, 300, DT)],
                                   rng, 300)
        jump_rows = caller_inputs(fv.random_states(mp, rng, 250), rng, 10**9)
        for rows, independent in ((drive_rows, False), (jump_rows, True)):
            cols = run_compare(toml, table_path, traj_csv, rows, independent)
            compare_augmented(cols, rows, vf, table, traj, independent, worst)
    with capsys.disabled():
        print("\n" + worst.report(f"dare-actuator {name}"))
    assert worst.rows >= 4 * (600 + 250) - 40
    assert min(worst.rate_limited, worst.clamped, worst.measured) > 100


def zlib_seed(text: str) -> int:
    import zlib
    return zlib.crc32(text.encode())
