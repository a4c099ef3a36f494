"""Standard paths: arc-length sampling, exact heading and curvature, continuity, geometry of
each kind, peak lateral acceleration, CSV round trip, and the latctl-traj gen CLI."""

import math

import numpy as np
import pytest

from latctl import paths, traj_cli

DS = 0.5
ALL = {
    "straight": paths.straight(120.0, DS),
    "circle": paths.circle(30.0, DS),
    "iso-dlc": paths.iso_double_lane_change(DS),
    "highway-dlc": paths.highway_double_lane_change(30.0, 2.0, ds=DS),
    "s-curve": paths.s_curve(40.0, ds=DS),
}


@pytest.mark.parametrize("name", ALL)
def test_sampled_by_arc_length_with_consistent_heading_and_curvature(name):
    p = ALL[name]
    step = np.hypot(np.diff(p.x), np.diff(p.y))
    kmax = np.max(np.abs(p.kappa))
    # chords of a curve are shorter than its arcs by ds³κ²/24: far below 1e-4 here
    np.testing.assert_allclose(step, DS, rtol=1e-4)
    # a chord's direction is the mean of its end headings up to ds²·|κ'|/8
    chord = np.arctan2(np.diff(p.y), np.diff(p.x))
    mid = p.theta[:-1] + 0.5 * np.angle(np.exp(1j * np.diff(p.theta)))
    assert np.max(np.abs(np.angle(np.exp(1j * (chord - mid))))) < 5e-4
    # κ is the heading's rate of change along the path: Δθ/Δs is the mean of κ over the step;
    # the end-point average misses it by at most ds·|κ'|/8 (reached where κ' jumps, at the
    # joins of a transition with a straight) ≈ max|Δκ|/8; the chord is shorter than the arc by
    # a relative (ds·κ)²/24
    dtheta = np.angle(np.exp(1j * np.diff(p.theta)))
    tol = 1.2 * (np.max(np.abs(np.diff(p.kappa))) / 8 + kmax * (DS * kmax) ** 2 / 24) + 1e-12
    np.testing.assert_allclose(dtheta / step, 0.5 * (p.kappa[1:] + p.kappa[:-1]),
                               rtol=0, atol=tol)
    # continuous curvature: no jump between neighbours bigger than a small part of its range
    assert np.max(np.abs(np.diff(p.kappa))) <= 0.15 * kmax + 1e-12


def test_circle_geometry():
    R = 30.0
    p = paths.circle(R, DS)
    np.testing.assert_allclose(np.hypot(p.x, p.y - R), R, atol=1e-9)
    assert np.all(p.kappa == 1 / R)
    right = paths.circle(R, DS, left=False)
    np.testing.assert_allclose(right.y, -p.y, atol=1e-12)
    assert p.peak_lateral_accel(15.0) == pytest.approx(15.0 ** 2 / R)


def test_iso_double_lane_change_geometry():
    p = paths.iso_double_lane_change(0.05)
    sec = paths.ISO_3888_1_SECTIONS
    assert p.y[0] == 0 and p.y[-1] == pytest.approx(0.0, abs=1e-12)
    assert np.max(p.y) == pytest.approx(paths.ISO_3888_1_OFFSET_M, abs=1e-9)
    x0 = sec["entry"] + sec["change"]
    passing = (p.x >= x0) & (p.x <= x0 + sec["passing"])
    np.testing.assert_allclose(p.y[passing], 3.5, atol=1e-9)
    assert p.x[-1] == pytest.approx(sum(sec.values()), abs=0.05)
    assert np.all(p.kappa[p.x <= sec["entry"]] == 0)


def test_highway_lane_change_is_sized_for_the_peak_lateral_acceleration():
    for speed, accel in ((30.0, 2.0), (25.0, 1.0), (35.0, 3.0)):
        p = paths.highway_double_lane_change(speed, accel, ds=0.1)
        assert p.peak_lateral_accel(speed) == pytest.approx(accel, rel=2e-3)
        assert np.max(p.y) == pytest.approx(3.5, abs=1e-9)
    # small-slope check: peak κ of y = h(u/L − sin(2πu/L)/2π) is 2πh/L²
    L = paths.transition_length_for(3.5, 30.0, 2.0)
    assert 2 * math.pi * 3.5 / L ** 2 * 30.0 ** 2 == pytest.approx(2.0, rel=1e-2)


def test_s_curve_geometry():
    p = paths.s_curve(40.0, arc_length=60.0, straight_length=20.0, ds=0.25)
    assert np.max(p.kappa) == pytest.approx(1 / 40.0, rel=1e-3)
    assert np.min(p.kappa) == pytest.approx(-1 / 40.0, rel=1e-3)
    assert p.theta[-1] == pytest.approx(0.0, abs=1e-12)
    # the exit straight is parallel to the entry: y constant there
    exit_ = p.x > p.x[-1] - 15.0
    assert np.ptp(p.y[exit_]) < 1e-9


def test_moved_rotates_and_shifts():
    p = paths.circle(20.0, DS)
    q = p.moved(500000.0, -20000.0, math.pi / 2)
    np.testing.assert_allclose(q.x, 500000.0 - p.y, atol=1e-9)
    np.testing.assert_allclose(q.y, -20000.0 + p.x, atol=1e-9)
    np.testing.assert_allclose(q.kappa, p.kappa)
    assert q.theta[0] == pytest.approx(math.pi / 2)


def test_csv_round_trip(tmp_path):
    p = paths.iso_double_lane_change(DS).moved(512345.678, 1234567.891, 0.3)
    f = tmp_path / "p.csv"
    paths.write_csv(f, p)
    assert f.read_text().splitlines()[0] == "x,y,theta,kappa"
    back = paths.read_csv(f)
    np.testing.assert_allclose(back.as_array(), p.as_array(), rtol=1e-11, atol=1e-6)


def test_csv_rejects_bad_header(tmp_path):
    f = tmp_path / "bad.csv"
    f.write_text("x,y,heading,kappa\n0,0,0,0\n1,0,0,0\n")
    with pytest.raises(ValueError, match="header"):
        paths.read_csv(f)


def test_gen_cli_writes_csv_and_reports_peak_accel(tmp_path, capsys):
    out = tmp_path / "hw.csv"
    assert traj_cli.main(["gen", "highway-dlc", "--speed", "30", "--accel", "2",
                          "-o", str(out)]) == 0
    text = capsys.readouterr().out
    assert "peak lateral acceleration 2.000 m/s² at 30.0 m/s" in text
    assert paths.read_csv(out).peak_lateral_accel(30.0) == pytest.approx(2.0, rel=1e-3)


def test_cli_help_has_examples(capsys):
    with pytest.raises(SystemExit) as e:
        traj_cli.main(["--help"])
    assert e.value.code == 0
    assert "examples:" in capsys.readouterr().out
