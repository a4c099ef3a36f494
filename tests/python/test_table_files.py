"""Gain-table files and the latctl-table / latctl-step command lines (no scipy needed here).

Oracles: the committed tables/sedan.bin against a fresh `latctl-table gen`; the header against
the vehicle file read by tomllib (latctl.vehicle); rows, grid and interpolation against the
independent Python reader (latctl.table_file, zlib CRC, float64 interpolation). The gains'
agreement with scipy is checked in the reference tests.
"""

from __future__ import annotations

import re
import subprocess
from pathlib import Path

import numpy as np
import pytest

from latctl import table_file, vehicle

ROOT = Path(__file__).resolve().parents[2]
TABLE_TOOL = ROOT / "build/bin/latctl-table"
STEP_TOOL = ROOT / "build/bin/latctl-step"
TABLES = ROOT / "tables"
MAX_BYTES = 8192


def run(*args: object, stdin: str | None = None) -> subprocess.CompletedProcess[str]:
    return subprocess.run([str(a) for a in args], capture_output=True, text=True, input=stdin,
                          cwd=ROOT, timeout=120)


def gen(toml: Path, out: Path, *options: str) -> dict[str, str]:
    p = run(TABLE_TOOL, "gen", toml, "-o", out, *options)
    assert p.returncode == 0, p.stderr
    return dict(line.split(": ", 1) for line in p.stdout.splitlines())


@pytest.fixture(scope="module")
def fresh_sedan(tmp_path_factory: pytest.TempPathFactory) -> tuple[Path, dict[str, str]]:
    out = tmp_path_factory.mktemp("tables") / "sedan.bin"
    return out, gen(TABLES / "sedan.toml", out)


def test_committed_sedan_table_is_the_regenerated_one(fresh_sedan):
    out, _ = fresh_sedan
    assert (TABLES / "sedan.bin").read_bytes() == out.read_bytes(), (
        "tables/sedan.bin is stale: run `make tables-update` and commit it")


def test_generation_is_deterministic(fresh_sedan, tmp_path):
    out, _ = fresh_sedan
    again = tmp_path / "again.bin"
    gen(TABLES / "sedan.toml", again)
    assert again.read_bytes() == out.read_bytes()


@pytest.mark.parametrize("name", ["sedan", "sedan-lecture"])
def test_auto_grid_tables_meet_size_and_report_bounds(name, tmp_path):
    out = tmp_path / f"{name}.bin"
    report = gen(TABLES / f"{name}.toml", out)
    size = out.stat().st_size
    assert size <= MAX_BYTES
    assert int(report["bytes"]) == size
    assert float(report["max_residual"].split()[0]) < 1e-9
    assert float(report["max_interp_error"].split()[0]) <= 1e-4
    t = table_file.load(out)
    assert 1 <= len(t.segments) <= 8
    assert t.total_bytes == 404 + (4 * t.n_gains + 16) * len(t.rows) + 4
    # the certificate's worst figures are reported and are the stored rows' worst
    assert float(report["max_spectral_radius"].split()[0]) == pytest.approx(
        t.certificate[:, 0].max(), abs=1e-6)
    assert float(report["min_delay_margin"].split()[0]) == pytest.approx(
        1e3 * t.certificate[:, 1].min(), abs=0.06)


def test_auto_grid_bounds_trade_rows_for_error(tmp_path):
    loose = gen(TABLES / "sedan.toml", tmp_path / "loose.bin", "--tolerance", "1e-3")
    assert float(loose["max_interp_error"].split()[0]) <= 1e-3
    strict = gen(TABLES / "sedan.toml", tmp_path / "strict.bin", "--tolerance", "1e-5",
                 "--max-bytes", "65536")  # 1e-5 needs ≈ 466 rows: more than 8 KiB
    assert float(strict["max_interp_error"].split()[0]) <= 1e-5
    assert int(loose["rows"]) < int(strict["rows"])
    p = run(TABLE_TOOL, "gen", TABLES / "sedan.toml", "-o", tmp_path / "o.bin", "--max-bytes",
            "1024")
    # 1024 bytes hold (1024 - 408) / (8·4 + 16) = 12 rows of the dare-actuator table
    assert p.returncode == 2 and "more than the 12 the size limit allows" in p.stderr


def table_for(name: str, tmp_path: Path) -> Path:
    """A fresh table for the auto-grid files; the 5000-row uniform one (a minute to certify)
    as `make` built it (this test's make target depends on every build/tables/NAME.bin)."""
    if name == "sedan-lecture-uniform":
        return ROOT / "build" / "tables" / f"{name}.bin"
    out = tmp_path / f"{name}.bin"
    gen(TABLES / f"{name}.toml", out)
    return out


@pytest.mark.parametrize("name", ["sedan", "sedan-lecture", "sedan-lecture-uniform"])
def test_header_holds_the_vehicle_file_values(name, tmp_path):
    t = table_file.load(table_for(name, tmp_path))
    vf = vehicle.load(TABLES / f"{name}.toml")  # tomllib, rounded to float32 like the C parser
    assert t.chassis == vf.chassis
    assert t.ts == vf.ts and t.method == vf.method
    assert t.weight_speeds == vf.weight_speeds
    assert t.q_rows == vf.q_rows and t.r_rows == vf.r_rows
    assert (t.actuator_delay, t.actuator_lag) == (vf.actuator_delay, vf.actuator_lag)
    assert t.v_min == vf.v_min and t.v_max == vf.v_max
    assert t.segments[0].v0 == vf.v_min
    last = t.segments[-1]
    assert last.v0 + last.dv * (last.n_points - 1) == pytest.approx(vf.v_max, rel=1e-6)
    # the road-wheel angle model, from its closed forms (D = m·ts + θ; float32 as stored)
    periods = vf.actuator_delay / vf.ts
    m = round(periods) if abs(periods - round(periods)) <= 1e-6 else int(np.floor(periods))
    theta = max(vf.actuator_delay - m * vf.ts, 0.0) if abs(periods - m) > 1e-6 else 0.0
    tau = vf.actuator_lag
    assert t.act_m == m
    assert t.act_phi == pytest.approx(np.exp(-vf.ts / tau), rel=1e-6)
    assert t.act_g0 == pytest.approx(1 - np.exp(-(vf.ts - theta) / tau), rel=1e-6)
    assert t.act_g1 == pytest.approx(np.exp(-(vf.ts - theta) / tau) * (1 - np.exp(-theta / tau)),
                                     abs=1e-7)
    if vf.method == "dare-actuator":
        assert t.n_delay == max(m + (theta > 0), 1)
        assert t.n_gains == 5 + t.n_delay
    else:
        assert (t.n_gains, t.n_delay) == (4, 0)


def test_uniform_lecture_table_is_the_5000_point_grid(tmp_path):
    out = table_for("sedan-lecture-uniform", tmp_path)
    t = table_file.load(out)
    assert len(t.segments) == 1 and len(t.rows) == 5000
    assert t.segments[0].dv == pytest.approx(0.01, rel=1e-6)
    assert t.grid()[-1] == pytest.approx(50.0, rel=1e-6)
    assert out.stat().st_size == 404 + (16 + 16) * 5000 + 4


def test_default_table_is_dare_actuator_with_the_weight_schedule(fresh_sedan):
    out, report = fresh_sedan
    t = table_file.load(out)
    assert t.method == "dare-actuator" and report["method"] == "dare-actuator"
    assert t.weight_speeds == (0.0, 20.0, 50.0)
    assert t.r_rows == tuple(float(np.float32(x)) for x in (0.1, 0.1, 0.2))
    # the auto grid puts a segment boundary on the schedule's kink at 20 m/s
    starts = [s.v0 for s in t.segments]
    assert any(abs(v - 20.0) < 1e-5 for v in starts), starts
    # issue 11: delay margin >= 50 ms at every speed 1 ... 50 m/s
    grid = t.grid()
    assert np.all(t.certificate[grid >= 1.0, 1] >= 0.050)
    assert np.all(t.certificate[:, 0] < 1.0)


def parse_csv(text: str, n_gains: int = 8) -> np.ndarray:
    lines = text.splitlines()
    assert lines[0] == "v," + ",".join(f"k{i + 1}" for i in range(n_gains))
    return np.array([[float(x) for x in line.split(",")] for line in lines[1:]])


def test_dump_csv_is_every_row_at_its_grid_speed(fresh_sedan):
    out, _ = fresh_sedan
    p = run(TABLE_TOOL, "dump", out, "--csv")
    assert p.returncode == 0, p.stderr
    d = parse_csv(p.stdout)
    t = table_file.load(out)
    np.testing.assert_allclose(d[:, 0], t.grid(), rtol=1e-8)
    np.testing.assert_allclose(d[:, 1:], t.rows, rtol=1e-8)  # %.9g round-trips float32


def test_dump_at_is_the_interpolated_gain(fresh_sedan):
    out, _ = fresh_sedan
    t = table_file.load(out)
    rng = np.random.default_rng(7)
    speeds = np.concatenate([[-1.0, 0.0, 0.01, 50.0, 80.0], t.grid()[1:-1:7],
                             rng.uniform(0.01, 50.0, 60)])
    p = run(TABLE_TOOL, "dump", out, "--at", ",".join(f"{v:.9g}" for v in speeds))
    assert p.returncode == 0, p.stderr
    d = parse_csv(p.stdout)
    assert len(d) == len(speeds)
    scale = np.max(np.abs(t.rows), axis=0)
    for row in d:
        # the C lookup is float32; 1e-6 of each gain's range covers its rounding
        assert np.all(np.abs(row[1:] - t.gain_at(row[0])) <= 1e-6 * scale), row


def test_info_prints_the_header_weights_and_certificate(fresh_sedan):
    out, _ = fresh_sedan
    p = run(TABLE_TOOL, "info", out)
    assert p.returncode == 0, p.stderr
    t = table_file.load(out)
    assert f"rows: {len(t.rows)}" in p.stdout
    assert f"segments: {len(t.segments)}" in p.stdout
    assert "method: dare-actuator" in p.stdout and "gains: 8" in p.stdout
    assert f"bytes: {t.total_bytes}" in p.stdout
    assert "actuator_delay: 0.0299999993" in p.stdout and "actuator_lag: 0.100000001" in p.stdout
    assert (f"actuator_model: delta[k+1] = {t.act_phi:.9g} delta[k] + {t.act_g0:.9g} u[k-3]"
            in p.stdout)
    assert "weight 2: v 50 q [1, 0, 1, 0] r 0.200000003" in p.stdout
    rows = [line for line in p.stdout.splitlines() if line.startswith("certificate ")]
    assert len(rows) == len(t.rows)
    cert = np.array([[float(x) for x in line.split(": ")[1].split(",")] for line in rows])
    np.testing.assert_allclose(cert[:, 0], t.grid(), rtol=1e-5)
    np.testing.assert_allclose(cert[:, 1], t.certificate[:, 0], atol=1e-6)
    np.testing.assert_allclose(cert[:, 2], 1e3 * t.certificate[:, 1], atol=0.06)
    worst = 1e3 * t.certificate[:, 1].min()
    assert re.search(rf"min_delay_margin: {worst:.1f} ms", p.stdout), p.stdout[-400:]


# ---- errors: exit 1 for bad use, 2 for bad input, one line naming the problem ---------------

@pytest.mark.parametrize("args", [[], ["frobnicate"], ["gen", "tables/sedan.toml"],
                                  ["gen", "tables/sedan.toml", "-x", "o.bin"], ["dump", "t.bin"],
                                  ["dump", "tables/sedan.bin", "--at", "1,,2"],
                                  ["dump", "tables/sedan.bin", "--at", "fast"], ["info"],
                                  ["gen", "tables/sedan.toml", "-o", "o.bin", "--tolerance", "0"],
                                  ["gen", "tables/sedan.toml", "-o", "o.bin", "--max-bytes"]])
def test_bad_use_exits_1_with_usage(args):
    p = run(TABLE_TOOL, *args)
    assert p.returncode == 1
    assert "usage: latctl-table" in p.stderr


def write_vehicle(tmp_path: Path, **changes: str) -> Path:
    text = (TABLES / "sedan.toml").read_text()
    for key, value in changes.items():
        text, n = re.subn(rf"(?m)^{key}\s*=.*$", f"{key} = {value}", text)
        assert n == 1, key
    path = tmp_path / "v.toml"
    path.write_text(text)
    return path


@pytest.mark.parametrize("changes,needle", [
    ({"cf": "110000"}, "v.toml:{line}: key 'cf': must be < 0"),
    ({"q": "[1, 1, 1]"}, "key 'q'"),
    ({"method": '"lqr"'}, "key 'method'"),
    ({"grid": '"uniform"'}, "missing key 'grid_step'"),
])
def test_bad_vehicle_file_exits_2_naming_the_key(tmp_path, changes, needle):
    p = run(TABLE_TOOL, "gen", write_vehicle(tmp_path, **changes), "-o", tmp_path / "o.bin")
    assert p.returncode == 2
    key = next(iter(changes))
    lines = (TABLES / "sedan.toml").read_text().splitlines()
    line = 1 + next(i for i, text in enumerate(lines) if re.match(rf"{key}\s*=", text))
    assert needle.format(line=line) in p.stderr and p.stderr.count("\n") == 1
    assert not (tmp_path / "o.bin").exists()


@pytest.mark.parametrize("method", ['"care"', '"dare"'])
def test_unsolvable_problem_exits_2_naming_the_speed(tmp_path, method):
    # q1 = 0 leaves e_d unobserved at eigenvalue 0: no stabilising solution exists
    p = run(TABLE_TOOL, "gen", write_vehicle(tmp_path, q="[0, 1, 1, 1]", method=method), "-o",
            tmp_path / "o.bin")
    assert p.returncode == 2
    assert re.search(r"v = [0-9.]+ m/s: no stabilising solution", p.stderr), p.stderr
    assert not (tmp_path / "o.bin").exists()


def test_unstable_design_is_refused_naming_the_speed(tmp_path):
    # a CARE design knows nothing of the EPS: with a light r and the longest delay the file
    # allows, the certificate's loop (the plant with its 160 ms delay and lag) is unstable
    p = run(TABLE_TOOL, "gen", write_vehicle(tmp_path, method='"care"', r="0.01",
                                             actuator_delay="0.16"), "-o", tmp_path / "o.bin")
    assert p.returncode == 2, p.stdout
    assert re.search(r"v = [0-9.]+ m/s: the closed loop is unstable \(spectral radius "
                     r"1\.[0-9]+ >= 1 with the actuator's 160 ms delay and 100 ms lag\)", p.stderr)
    assert p.stderr.count("\n") == 1
    assert not (tmp_path / "o.bin").exists()


def test_thin_margins_warn_once_per_speed(tmp_path):
    out = tmp_path / "o.bin"
    # corners this far out move the weights to the path's end (robust_design.hpp): more rows
    p = run(TABLE_TOOL, "gen", write_vehicle(tmp_path, min_delay_margin="0.2",
                                             min_stiffness_factor_range="[0.7, 9]"), "-o", out,
            "--max-bytes", "65536")
    assert p.returncode == 0, p.stderr
    t = table_file.load(out)
    grid, cert = t.grid(), t.certificate
    delay_lines = re.findall(r"latctl-table: warning: v = ([0-9.e+-]+) m/s: delay margin "
                             r"([0-9.]+) ms < min_delay_margin 200.0 ms", p.stderr)
    thin = cert[:, 1] < 0.2
    assert 0 < len(delay_lines) == int(thin.sum())
    np.testing.assert_allclose([float(v) for v, _ in delay_lines], grid[thin], rtol=1e-5)
    stiff_lines = re.findall(r"warning: v = ([0-9.e+-]+) m/s: stable for stiffness factors "
                             r"\[[0-9.]+, ([0-9.]+)\], not all of min_stiffness_factor_range "
                             r"\[0.7, 9\]", p.stderr)
    narrow = (cert[:, 2] > np.float32(0.7)) | (cert[:, 3] < 9.0)
    # (the path's end, heavy yaw damping, may well reach this stiffness range: then no line)
    assert len(stiff_lines) == int(narrow.sum())
    # and one line for the rows still short of a corner at the path's end
    corner_lines = re.findall(r"warning: (\d+) rows between v = [0-9.e+-]+ and [0-9.e+-]+ m/s are "
                              r"unstable at a corner \(200.0 ms more delay, stiffness factor 0.7 "
                              r"or 9\) even at the path's end", p.stderr)
    assert len(corner_lines) == 1 and f"{corner_lines[0]} of {len(grid)} rows miss" in p.stdout
    assert p.stderr.count("\n") == len(delay_lines) + len(stiff_lines) + 1


def test_missing_files_exit_2(tmp_path):
    p = run(TABLE_TOOL, "gen", tmp_path / "none.toml", "-o", tmp_path / "o.bin")
    assert p.returncode == 2 and "none.toml: cannot open" in p.stderr
    p = run(TABLE_TOOL, "dump", tmp_path / "none.bin", "--csv")
    assert p.returncode == 2 and "none.bin: cannot open" in p.stderr


@pytest.mark.parametrize("damage,needle", [
    (lambda b: b[:-1], "bad size"),
    (lambda b: b[:100] + bytes([b[100] ^ 1]) + b[101:], "CRC mismatch"),
    (lambda b: b"XXXX" + b[4:], "bad magic"),
])
def test_damaged_table_exits_2(fresh_sedan, tmp_path, damage, needle):
    out, _ = fresh_sedan
    bad = tmp_path / "bad.bin"
    bad.write_bytes(damage(out.read_bytes()))
    for args in (["dump", bad, "--csv"], ["info", bad]):
        p = run(TABLE_TOOL, *args)
        assert p.returncode == 2
        assert needle in p.stderr, p.stderr
        assert p.stdout == ""


# ---- latctl-step ----------------------------------------------------------------------------

@pytest.fixture()
def straight_path(tmp_path: Path) -> Path:
    path = tmp_path / "path.csv"
    xs = 400000.0 + np.arange(0.0, 200.0, 1.0)
    path.write_text("x,y,theta,kappa\n" + "".join(f"{x:.3f},1200000.000,0,0\n" for x in xs))
    return path


def test_step_refuses_a_table_for_another_vehicle(tmp_path, straight_path):
    r = vehicle.load(TABLES / "sedan.toml").r
    other = write_vehicle(tmp_path, r=f"{2 * r:.9g}")  # one r for every weight speed
    p = run(STEP_TOOL, "--vehicle", other, "--table", TABLES / "sedan.bin", "--traj",
            straight_path, stdin="x,y,phi,vx,vy,yaw_rate\n")
    assert p.returncode == 2
    assert "was not solved for" in p.stderr
    assert f"r[1]: table {r:.9g}, vehicle file {2 * r:.9g}" in p.stderr


def test_step_one_output_row_per_state_with_the_tables_gains(fresh_sedan, straight_path):
    out, _ = fresh_sedan
    speeds = [1.0, 5.0, 12.5, 30.0]
    states = "x,y,phi,vx,vy,yaw_rate\n" + "".join(
        f"{400010.0 + i},{1200000.25},0,{v},0,0\n" for i, v in enumerate(speeds))
    p = run(STEP_TOOL, "--vehicle", TABLES / "sedan.toml", "--table", out, "--traj",
            straight_path, stdin=states)
    assert p.returncode == 0, p.stderr
    lines = p.stdout.splitlines()
    assert lines[0] == "delta,delta_ff,e_d,e_d_dot,e_phi,e_phi_dot,k_r,k1,k2,k3,k4,index,flags"
    rows = np.array([[float(x) for x in line.split(",")] for line in lines[1:]])
    assert len(rows) == len(speeds)
    t = table_file.load(out)
    scale = np.max(np.abs(t.rows), axis=0)
    for v, row in zip(speeds, rows):
        assert np.all(np.abs(row[7:11] - t.gain_at(v)[:4]) <= 1e-6 * scale[:4]), row
        # e_d: 0.25 m left of a straight path, heading along it (so preview keeps it)
        assert row[2] == pytest.approx(0.25, abs=1e-6)


@pytest.mark.parametrize("args,stdin,code", [
    ([], "", 1),
    (["--vehicle", "tables/sedan.toml", "--table", "tables/sedan.bin"], "", 1),
    (["--dt", "-1"], "", 1),
    (["--vehicle", "tables/sedan.toml", "--table", "tables/sedan.bin", "--traj", "PATH"],
     "x,y\n", 2),
    (["--vehicle", "tables/sedan.toml", "--table", "tables/sedan.bin", "--traj", "PATH"],
     "x,y,phi,vx,vy,yaw_rate\n1,2,3\n", 2),
])
def test_step_errors(straight_path, args, stdin, code):
    args = [str(straight_path) if a == "PATH" else a for a in args]
    p = run(STEP_TOOL, *args, stdin=stdin)
    assert p.returncode == code, p.stderr
    assert p.stderr.startswith("latctl-step: ")


# ---- latctl.vehicle reads the same keys as the C parser ---------------------------------------

def f32(x: float) -> float:
    return float(np.float32(x))


def test_python_vehicle_reader_has_every_key():
    vf = vehicle.load(TABLES / "sedan.toml")
    assert (vf.actuator_delay, vf.actuator_lag) == (f32(0.03), f32(0.1))
    assert vf.weight_speeds == (0.0, 20.0, 50.0)
    assert vf.q_rows == ((1.0, 0.0, 1.0, 0.0),) * 3 and vf.r_rows == (f32(0.1), f32(0.1), f32(0.2))
    assert vf.max_feedback_lat_error == f32(0.3) and vf.min_delay_margin == f32(0.05)
    assert vf.min_stiffness_factor_range == (f32(0.7), f32(1.4))
    assert (vf.engage_blend_time, vf.engage_max_lat_error, vf.engage_max_heading_error) == (
        1.0, 1.0, f32(0.2))
    assert (vf.driver_torque_threshold, vf.driver_override_time, vf.driver_release_time) == (
        1.5, f32(0.1), 1.0)
    assert (vf.actuator_mismatch_tolerance, vf.actuator_mismatch_time) == (f32(0.05), f32(0.3))
    assert (vf.max_lat_accel, vf.max_lat_jerk) == (f32(3.5886), 5.0)
    q, r = vf.weights_at(35.0)  # halfway from 20 to 50 m/s
    assert list(q) == [1.0, 0.0, 1.0, 0.0] and r == pytest.approx(0.15, rel=1e-6)
    assert vf.weights_at(80.0)[1] == f32(0.2) and vf.weights_at(-1.0)[1] == f32(0.1)


def test_python_vehicle_reader_defaults_and_errors(tmp_path):
    lecture = vehicle.load(TABLES / "sedan-lecture.toml")
    assert lecture.weight_speeds == (0.0,) and lecture.q_rows == ((1.0, 1.0, 1.0, 1.0),)
    assert lecture.max_lat_accel == pytest.approx(3.5886, rel=1e-6)
    assert lecture.engage_blend_time == 1.0 and lecture.min_stiffness_factor_range[1] == f32(1.4)
    for changes, needle in (({"r": "[0.1, 0.2]"}, "key 'r': expected 1 or 3"),
                            ({"q": "[[1, 0, 1, 0], [1, 0, 1, 0]]"}, "key 'q': expected 1 or 3"),
                            ({"weight_speeds": "[0, 20, 20]"}, "strictly increasing"),
                            ({"actuator_lag": "0"}, "actuator_lag"),
                            ({"min_stiffness_factor_range": "[1.1, 1.4]"}, "lo <= 1 <= hi")):
        with pytest.raises(vehicle.VehicleFileError, match=re.escape(needle)):
            vehicle.load(write_vehicle(tmp_path, **changes))
