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


def vehicle_variant(tmp_path: Path, **values) -> Path:
    """sedan.toml with some controller keys replaced (the table still matches: none of these
    enter the gains)."""
    text = SEDAN.read_text()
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
