"""The fixed-point core (firmware/core_q) against the float core and the float64 reference.

build/bin/latq-compare runs lat_cycle_run and latq_cycle_run side by side on the same state
rows (each with its own context), so both see exactly the same inputs; latctl.reference (float64,
written from the equations, not from either C core) is the independent oracle.

Bound: the fixed core's δ (the output and the command before limits) differs from the float
core's, and from the float64 reference, by at most DELTA_BOUND = 5e-5 rad on every row here (the
issue asked for ≤ 1e-3). Where it comes from: positions are Q16 m (lsb 15 µm; latq_types.h), so
the pose (mm → Q16), each point (float → Q16) and e_d itself round by ≤ 7.6 µm each: |Δe_d| ≤
23 µm, which moves e_s and so θ_r by κ·23 µm and ė_d by vx·that; through the lecture weights'
k1 ≈ 0.32 and k2 ≤ 0.28 that is ≤ ~2e-5 rad, the worst measured here (the tuned sedan's gains
are smaller: ~6e-6); everything else (gains 6e-8, sin/cos 2e-9, δ 6e-8) is two orders smaller.
The float32 core is within ~6e-6 of float64 on the same rows.

Also asserted on every row: same flags (the angle/rate-limit bits may differ where δ before
limits is within rounding of a limit), same matched index (unless the two candidate points are
equidistant to within rounding: then that row is skipped, and such rows must stay under 1 %),
and zero saturations.

Inputs (latctl.fixed_vectors): five standard paths placed far from the map origin (a 1 234 km /
−987 km local-frame origin: the mm → local step matters), driven along at 1 … 40 m/s with noisy
pose and velocities (windowed search, rate limit), and independent random states (fresh
context, full search each time); the tuned sedan with preview on and off and both θ_r modes,
and the lecture's vehicle file (larger gains) with its own table; and the HIL scenarios'
closed-loop inputs (latctl.scenarios, driven by the offline runner, CAN-quantised) — no
recorded HIL inputs are committed, so these are regenerated each run.
"""

import io
import subprocess
import zlib
from pathlib import Path

import numpy as np
import pytest

from latctl import fixed_vectors as fv, paths, reference as ref, table_file, vehicle
from latctl.scenarios import registry, runner
from test_core_vs_reference import vehicle_variant  # sedan.toml with controller keys replaced

ROOT = Path(__file__).resolve().parents[2]
COMPARE = ROOT / "build" / "bin" / "latq-compare"
TABLE = ROOT / "build" / "tables" / "sedan.bin"
SEDAN = ROOT / "tables" / "sedan.toml"
LECTURE = ROOT / "tables" / "sedan-lecture.toml"
LECTURE_TABLE = ROOT / "build" / "tables" / "sedan-lecture.bin"
DT = float(np.float32(0.01))
DELTA_BOUND = 5e-5  # rad
LIMIT_BITS = ref.FLAG_ANGLE_LIMIT | ref.FLAG_RATE_LIMIT
COLUMNS = ("delta,delta_ff,e_d,e_d_dot,e_phi,e_phi_dot,k_r,k1,k2,k3,k4,index,flags,"
           "delta_unlimited,preview_index,act_pred,act_delta,n_gains").split(",") + \
    [f"k{i}" for i in range(5, 22)]


def require(path: Path) -> Path:
    if not path.exists():
        pytest.fail(f"{path.relative_to(ROOT)} is missing: run `make` first")
    return path


def write_traj(path: Path, pts: np.ndarray) -> None:
    lines = ["x,y,theta,kappa"] + [",".join(f"{v:.17g}" for v in row) for row in pts]
    path.write_text("\n".join(lines) + "\n")


def states_csv(states: list[ref.State]) -> str:
    lines = ["x,y,phi,vx,vy,yaw_rate"]
    lines += [f"{s.x_mm / 1000:.3f},{s.y_mm / 1000:.3f},{s.phi:.9g},{s.vx:.9g},{s.vy:.9g},"
              f"{s.yaw_rate:.9g}" for s in states]
    return "\n".join(lines) + "\n"


def run_compare(vehicle_toml: Path, traj_csv: Path, states: list[ref.State],
                independent: bool = False, table: Path = TABLE) -> dict:
    cmd = [str(require(COMPARE)), "--vehicle", str(vehicle_toml), "--table", str(require(table)),
           "--traj", str(traj_csv)] + (["--independent"] if independent else [])
    out = subprocess.run(cmd, input=states_csv(states), capture_output=True, text=True)
    assert out.returncode == 0, out.stderr
    header = out.stdout.splitlines()[0].split(",")
    assert header == COLUMNS + ["q_" + c for c in COLUMNS] + ["saturations"]
    rows = np.loadtxt(io.StringIO(out.stdout), delimiter=",", skiprows=1, ndmin=2)
    assert len(rows) == len(states)
    return {name: rows[:, i] for i, name in enumerate(header)}


PATHS = {
    "straight": lambda: paths.straight(300.0, 0.5),
    "circle30": lambda: paths.circle(30.0, 0.25),
    "iso_dlc": lambda: paths.iso_double_lane_change(0.5),
    "s_curve": lambda: paths.s_curve(),
    "highway_dlc": lambda: paths.highway_double_lane_change(),
}

VARIANTS = [dict(), dict(preview_time=0.2), dict(theta_ref="apollo", preview_time=0.1)]


def check(cols: dict, states: list[ref.State], vf: vehicle.VehicleFile, traj: ref.Trajectory,
          table: table_file.Table, label: str, independent: bool) -> float:
    """Assert the bound and the structure on every row; returns the worst |δ_q − δ_f|."""
    assert np.all(cols["saturations"] == 0), f"{label}: the fixed core saturated"
    worst = 0.0
    ties = 0
    ctx = ref.Context()
    for n, st in enumerate(states):
        if independent:
            ctx = ref.Context()
        r = ref.cycle(ctx, vf, table.gain_at, traj, st, DT)
        where = f"{label} row {n}: {st}"
        f_idx, q_idx = int(cols["index"][n]), int(cols["q_index"][n])
        if f_idx != q_idx:
            # only a near-tie in distance (two points equidistant within the cores' rounding,
            # or a circle's centre) may split the cores; then each is right about its own point
            # and this row's δ is not comparable
            d2 = ref.squared_distances(traj.points, *r.pred[:2])
            assert abs(d2[f_idx] - d2[q_idx]) < 1e-4 * (1.0 + d2[f_idx]), where
            ties += 1
            continue
        # a limit flag may flip when δ before limits lies within rounding of a limit (then δ
        # itself still agrees within the bound, asserted next)
        f_flags, q_flags = int(cols["flags"][n]), int(cols["q_flags"][n])
        assert f_flags & ~LIMIT_BITS == q_flags & ~LIMIT_BITS, where
        for col, r_val in (("delta", r.delta), ("delta_unlimited", r.delta_unlimited)):
            d_q, d_f = cols["q_" + col][n], cols[col][n]
            assert abs(d_q - d_f) <= DELTA_BOUND, f"{where}: {col} fixed {d_q} float {d_f}"
            assert abs(d_q - r_val) <= DELTA_BOUND, f"{where}: {col} fixed {d_q} ref {r_val}"
            worst = max(worst, abs(d_q - d_f))
    assert ties <= len(states) // 100, f"{label}: {ties} index ties in {len(states)} rows"
    return worst


def compare_on_path(tmp_path: Path, name: str, toml: Path, table_path: Path, seed: str) -> None:
    vf = vehicle.load(toml)
    table = table_file.load(require(table_path))
    pts = fv.far_away(PATHS[name]())
    traj_csv = tmp_path / f"{name}.csv"
    write_traj(traj_csv, pts)
    traj = ref.Trajectory.from_map(pts)
    rng = np.random.default_rng(zlib.crc32(seed.encode()))
    drive = [s for _ in range(3) for s in fv.drive_states(pts, rng, 300, DT)]
    jumps = fv.random_states(pts, rng, 300)
    for label, states, independent in (("drive", drive, False), ("random", jumps, True)):
        cols = run_compare(toml, traj_csv, states, independent, table_path)
        worst = check(cols, states, vf, traj, table, f"{name} {label}", independent)
        print(f"{seed} {label}: worst |δ_fixed − δ_float| = {worst:.2e} rad")


@pytest.mark.parametrize("variant", VARIANTS, ids=lambda v: "-".join(f"{k}{x}" for k, x in
                                                                      v.items()) or "default")
@pytest.mark.parametrize("name", sorted(PATHS))
def test_fixed_matches_float_and_reference(tmp_path: Path, name: str, variant: dict) -> None:
    toml = vehicle_variant(tmp_path, SEDAN, **variant) if variant else SEDAN
    compare_on_path(tmp_path, name, toml, TABLE, f"{name} {variant}")


@pytest.mark.parametrize("name", sorted(PATHS))
def test_fixed_matches_float_and_reference_with_lecture_gains(tmp_path: Path, name: str) -> None:
    compare_on_path(tmp_path, name, LECTURE, LECTURE_TABLE, f"{name} lecture")


def can_quantised(rec: dict, k: int) -> ref.State:
    """Row k of a scenario recording as latctld would receive it over CAN (dbc/latctl.dbc
    resolutions: pose 1 mm, heading 1e-4 rad wrapped, VX/VY 0.01 m/s, yaw rate 1e-4 rad/s)."""
    q = lambda v, lsb: round(float(v) / lsb) * lsb  # noqa: E731
    return ref.quantise_state(float(rec["x"][k]), float(rec["y"][k]),
                              q(ref.wrap(float(rec["phi"][k])), 1e-4), q(rec["vx"][k], 0.01),
                              q(rec["vy"][k], 0.01), q(rec["yaw_rate"][k], 1e-4))


HIL_SCENARIOS = sorted(name for name, sc in registry.all_scenarios().items()
                       if sc.offline_ok and not sc.faults and sc.event is None)


@pytest.mark.parametrize("name", HIL_SCENARIOS)
def test_fixed_matches_float_over_the_hil_scenarios(tmp_path: Path, name: str) -> None:
    """The HIL scenarios' inputs (latctl.scenarios: each path, speed profile and start, driven
    closed-loop by the offline runner, as tests/hil plays them to latctld), CAN-quantised, run
    through both cores in one persistent context."""
    sc = registry.get(name)
    res = runner.run_offline(sc, runner.RunOptions(mode="offline"))
    pts = res.path.as_array()
    traj_csv = tmp_path / f"{name}.csv"
    write_traj(traj_csv, pts)
    states = [can_quantised(res.rec, k) for k in range(len(res.rec["t"]))]
    cols = run_compare(SEDAN, traj_csv, states)
    worst = check(cols, states, vehicle.load(SEDAN), ref.Trajectory.from_map(pts),
                  table_file.load(require(TABLE)), f"scenario {name}", independent=False)
    print(f"scenario {name}: {len(states)} cycles, worst |δ_fixed − δ_float| = {worst:.2e} rad")


def test_driving_past_the_path_end_searches_alike(tmp_path: Path) -> None:
    """Beyond the last point neither core trusts its window (a path end may meet the other
    end): FULL_SEARCH and PATH_END must come out the same, row by row, as well as δ."""
    pts = fv.far_away(paths.straight(100.0, 0.5))
    traj_csv = tmp_path / "straight.csv"
    write_traj(traj_csv, pts)
    c, s = np.cos(fv.HEADING_RAD), np.sin(fv.HEADING_RAD)
    states = [ref.quantise_state(pts[0, 0] + c * u - s * 0.3, pts[0, 1] + s * u + c * 0.3,
                                 fv.HEADING_RAD, 10.0, 0.0, 0.0)
              for u in np.arange(80.0, 120.0, 10.0 * DT)]
    cols = run_compare(SEDAN, traj_csv, states)
    flags = cols["flags"].astype(int)
    assert np.any(flags & ref.FLAG_FULL_SEARCH) and np.any(flags & ref.FLAG_PATH_END)
    check(cols, states, vehicle.load(SEDAN), ref.Trajectory.from_map(pts),
          table_file.load(require(TABLE)), "past the end", independent=False)


def test_far_and_extreme_inputs_are_refused_not_saturated(tmp_path: Path) -> None:
    """Inputs outside the Q formats (a speed of 3000 m/s, a pose 40 km from the trajectory
    origin) get BAD_INPUT with the output held and no saturation; the float core takes them."""
    pts = fv.far_away(paths.straight(100.0, 0.5))
    traj_csv = tmp_path / "straight.csv"
    write_traj(traj_csv, pts)
    x0, y0 = pts[10, 0], pts[10, 1]
    states = [ref.quantise_state(x0, y0, 0.7, 10.0, 0.0, 0.0),
              ref.quantise_state(x0, y0, 0.7, 3000.0, 0.0, 0.0),
              ref.quantise_state(x0 + 40_000.0, y0, 0.7, 10.0, 0.0, 0.0)]
    cols = run_compare(SEDAN, traj_csv, states)
    assert np.all(cols["saturations"] == 0)
    assert cols["q_flags"][0] == cols["flags"][0]
    for n in (1, 2):
        assert int(cols["q_flags"][n]) == ref.FLAG_BAD_INPUT
        assert cols["q_delta"][n] == cols["q_delta"][0]
        assert not int(cols["flags"][n]) & ref.FLAG_BAD_INPUT


# ---------------------------------------------------------------- the dare-actuator cycle
#
# Both cores on the test's own dare-actuator tables (augmented_tables, as in
# test_core_vs_reference) over multi-cycle drives with the caller's blend, measured angle and
# holds: the fixed core's history and estimate (Q28) must stay with the float core's over the
# whole sequence, δ within DELTA_BOUND of both the float core and the float64 reference, the
# estimate within it too, same flags, no saturation.

from test_core_vs_reference import (AUG_PATHS, AUG_VEHICLES, augmented_setup,  # noqa: E402
                                    caller_inputs, run_compare as run_compare_extended,
                                    zlib_seed)


@pytest.mark.parametrize("name", sorted(AUG_VEHICLES))
def test_fixed_matches_float_dare_actuator(tmp_path: Path, name: str) -> None:
    import copy
    import math

    toml, table_path, table, vf = augmented_setup(tmp_path, name)
    rng = np.random.default_rng(zlib_seed("fixed " + name))
    worst = {"delta": 0.0, "delta_unlimited": 0.0, "delta_ff": 0.0, "act_pred": 0.0}
    ties = n_rows = 0
    for pname, make in AUG_PATHS.items():
        pts = fv.far_away(make())
        traj_csv = tmp_path / f"{pname}.csv"
        write_traj(traj_csv, pts)
        traj = ref.Trajectory.from_map(pts)
        rows = caller_inputs([s for _ in range(2) for s in fv.drive_states(pts, rng, 300, DT)],
                             rng, 300)
        cols = run_compare_extended(toml, table_path, traj_csv, rows)
        assert np.all(cols["saturations"] == 0), f"{name} {pname}: the fixed core saturated"
        ctx = ref.Context()
        for n, (st, blend, measured, hold) in enumerate(rows):
            if not math.isnan(hold):
                ref.hold(ctx, float(np.float32(hold)))
            ctx.blend = blend
            ctx.measured = None if math.isnan(measured) else float(np.float32(measured))
            before = copy.deepcopy(ctx)
            r = ref.cycle(ctx, vf, table.gain_at, traj, st, DT)
            where = f"{name} {pname} row {n}: {st}"
            if int(cols["index"][n]) != int(cols["q_index"][n]) or \
                    int(cols["preview_index"][n]) != int(cols["q_preview_index"][n]):
                ties += 1  # a near-tie split the cores: this row's δ is not comparable
                ctx = before
                ref.cycle(ctx, vf, table.gain_at, traj, st, DT,
                          force_index=int(cols["q_index"][n]),
                          force_preview=int(cols["q_preview_index"][n]))
                continue
            f_flags, q_flags = int(cols["flags"][n]), int(cols["q_flags"][n])
            assert f_flags & ~LIMIT_BITS == q_flags & ~LIMIT_BITS, where
            for col, r_val in (("delta", r.delta), ("delta_unlimited", r.delta_unlimited),
                               ("delta_ff", r.delta_ff), ("act_pred", r.act_pred)):
                d_q, d_f = cols["q_" + col][n], cols[col][n]
                assert abs(d_q - d_f) <= DELTA_BOUND, f"{where}: {col} fixed {d_q} float {d_f}"
                assert abs(d_q - r_val) <= DELTA_BOUND, f"{where}: {col} fixed {d_q} ref {r_val}"
                worst[col] = max(worst[col], abs(d_q - d_f))
            n_rows += 1
    assert ties <= n_rows // 100, f"{name}: {ties} index ties in {n_rows} rows"
    print(f"{name}: {n_rows} cycles, worst |fixed − float| " +
          ", ".join(f"{k} {v:.2e}" for k, v in worst.items()))
