"""The reference's modules on cases whose answer is known by geometry, and its hold/limit/flag
semantics (those of firmware/core/lat_types.h)."""

import dataclasses
import math
from pathlib import Path

import numpy as np
import pytest

from latctl import lqr, paths, reference as ref, vehicle

ROOT = Path(__file__).resolve().parents[2]
VF = vehicle.load(ROOT / "tables" / "sedan-lecture.toml")  # preview 0: poses are not moved


def exact_gain(vx):
    return lqr.gain(VF.chassis, VF.q, VF.r, max(vx, VF.v_min))


def test_wrap():
    assert ref.wrap(math.pi) == math.pi
    assert ref.wrap(-math.pi) == math.pi  # (−π, π]
    assert ref.wrap(3 * math.pi / 2) == pytest.approx(-math.pi / 2)
    assert ref.wrap(-7.0) == pytest.approx(-7.0 + 2 * math.pi)
    assert ref.wrap(0.3 + 40 * math.pi) == pytest.approx(0.3, abs=1e-12)


def test_errors_on_a_heading_path():
    # a point heading 30° at (2, 1); the vehicle 0.7 m left of it and 0.4 m ahead
    th = math.radians(30)
    c, s = math.cos(th), math.sin(th)
    pt = np.array([2.0, 1.0, th, 0.0])
    x, y = 2.0 + 0.4 * c - 0.7 * s, 1.0 + 0.4 * s + 0.7 * c
    phi, vx, vy, r = th + 0.1, 10.0, 0.5, 0.2
    e, e_s, guarded = ref.errors(pt, x, y, phi, vx, vy, r, "seed")
    assert e[0] == pytest.approx(0.7) and e_s == pytest.approx(0.4) and not guarded
    assert e[2] == pytest.approx(0.1)
    assert e[1] == pytest.approx(vy * math.cos(0.1) + vx * math.sin(0.1))
    assert e[3] == pytest.approx(r)  # κ = 0: ė_φ = φ̇


def test_errors_on_a_circle_seed_and_apollo():
    R = 50.0
    kap = 1 / R
    # matched point at angle 0 of a left circle centred (0, R): (0, 0) heading 0
    pt = np.array([0.0, 0.0, 0.0, kap])
    # vehicle on a concentric circle of radius R − 1 (1 m left), tangent, 0.5 m along
    ang = 0.5 / R
    x, y = (R - 1) * math.sin(ang), R - (R - 1) * math.cos(ang)
    e, e_s, _ = ref.errors(pt, x, y, ang, 10.0, 0.0, 10.0 / R, "seed")
    assert e[0] == pytest.approx(1.0, abs=3e-3)  # nᵀd, first order in the 0.5 m offset
    # seed: θ_r = κ·e_s, close to the true tangent angle `ang` of the concentric circle
    assert e[2] == pytest.approx(ang - kap * e_s, abs=1e-12)
    # (e_s is measured on the path's tangent, (R − 1)·sin(ang), so the residual is κ·e_d·ang)
    assert abs(e[2]) == pytest.approx(kap * 1.0 * ang, rel=0.01)
    e_ap, _, _ = ref.errors(pt, x, y, ang, 10.0, 0.0, 10.0 / R, "apollo")
    assert e_ap[2] == pytest.approx(ang)
    # ṡ = vx/(1 − κ e_d) on the inner circle: yaw rate vx/R' matches κ·ṡ·(...) approximately
    s_dot = 10.0 * math.cos(e[2]) / (1 - kap * e[0])
    assert e[3] == pytest.approx(10.0 / R - kap * s_dot, abs=1e-12)


def test_curvature_guard():
    pt = np.array([0.0, 0.0, 0.0, 1.0])  # R = 1 m, centre (0, 1)
    e, _, guarded = ref.errors(pt, 0.0, 0.95, 0.0, 5.0, 0.0, 0.0, "seed")
    assert guarded
    assert e[3] == pytest.approx(0.0 - 1.0 * 5.0 / ref.MIN_DENOM)


def test_nearest_full_search_lowest_index_on_tie():
    pts = np.array([[0, 0, 0, 0], [1, 0, 0, 0], [2, 0, 0, 0], [1, 0, 0, 0]], dtype=float)
    assert ref.nearest(pts, 1.0, 0.3) == 1
    assert ref.nearest(pts, 1.5, 0.0) == 1  # 1 and 2 tie: lower index
    loop = paths.circle(10.0, ds=0.5).as_array()
    i = ref.nearest(loop, 0.0, -3.0)  # outside, below the start point
    assert i == 0


def test_predict():
    # no yaw rate: a straight step along the body axes
    x, y, phi = ref.predict(1.0, 2.0, math.pi / 2, 10.0, 1.0, 0.0, 0.1)
    assert (x, y, phi) == pytest.approx((1.0 - 0.1, 2.0 + 1.0, math.pi / 2))
    assert ref.predict(1.0, 2.0, 0.3, 10.0, 1.0, 0.5, 0.0) == (1.0, 2.0, 0.3)
    # with yaw rate: the arc, against scipy's integration of the rotating body velocity
    from scipy.integrate import quad
    rng = np.random.default_rng(5)
    for _ in range(200):
        phi0, vx, vy = rng.uniform(-3, 3), rng.uniform(0, 40), rng.uniform(-2, 2)
        w, t = rng.uniform(-1.5, 1.5) * rng.choice([1.0, 1e-7]), rng.uniform(0.01, 1.0)
        dx = quad(lambda s: vx * math.cos(phi0 + w * s) - vy * math.sin(phi0 + w * s), 0, t)[0]
        dy = quad(lambda s: vx * math.sin(phi0 + w * s) + vy * math.cos(phi0 + w * s), 0, t)[0]
        x, y, phi = ref.predict(3.0, -4.0, phi0, vx, vy, w, t)
        assert (x, y, phi) == pytest.approx((3.0 + dx, -4.0 + dy, phi0 + w * t), abs=1e-10)
    # a car on a circle (any slip) is predicted onto the same circle
    R, vx, vy = 50.0, 15.0, 0.4
    w = math.hypot(vx, vy) / R
    gamma = 0.2 + math.atan2(vy, vx)
    cx, cy = -R * math.sin(gamma), R * math.cos(gamma)
    for t in (0.05, 0.1, 0.5, 2.0):
        x, y, _ = ref.predict(0.0, 0.0, 0.2, vx, vy, w, t)
        assert math.hypot(x - cx, y - cy) == pytest.approx(R, abs=1e-12)


def test_limit():
    assert ref.limit(0.1, 0.0, 0.6, 0.4, 0.01) == (pytest.approx(0.004), ref.FLAG_RATE_LIMIT)
    d, f = ref.limit(0.9, 0.6, 0.6, 0.4, 0.01)
    assert d == 0.6 and f == ref.FLAG_ANGLE_LIMIT
    d, f = ref.limit(-0.9, 0.0, 0.6, 0.4, 0.01)
    assert d == pytest.approx(-0.004) and f == ref.FLAG_ANGLE_LIMIT | ref.FLAG_RATE_LIMIT
    assert ref.limit(0.001, 0.0, 0.6, 0.4, 0.01) == (0.001, 0)


def test_feedforward_is_neutral_steer_plus_understeer():
    k = exact_gain(20.0)
    ch = VF.chassis
    L = ch.a + ch.b
    # with k3 = 0 the formula is the classic L/R + K_us·a_y (K_us = m(b/Cα_f − a/Cα_r)/L)
    kus = ch.m * (ch.b / -ch.cf - ch.a / -ch.cr) / L
    assert ref.feedforward(VF, 20.0, 0.01, np.array([0, 0, 0, 0])) == \
        pytest.approx(0.01 * L + kus * 20.0 ** 2 * 0.01)
    assert ref.feedforward(VF, 20.0, 0.0, k) == 0.0
    assert ref.feedforward(VF, 20.0, -0.01, k) == -ref.feedforward(VF, 20.0, 0.01, k)


def _run(st, ctx=None, dt=0.01, traj=None):
    traj = traj or ref.Trajectory.from_map(paths.straight(100.0).moved(500000.0, 200000.0)
                                           .as_array())
    return ref.cycle(ctx or ref.Context(), VF, exact_gain, traj, st, dt)


def test_cycle_in_map_frame_at_utm_scale():
    # 500 km east: the local frame keeps mm resolution; vehicle 0.123 m left of the path
    st = ref.quantise_state(500000.0 + 40.25, 200000.123, 0.0, 10.0, 0.0, 0.0)
    r = _run(st)
    assert r.e[0] == pytest.approx(0.123, abs=1e-12)
    assert r.match_index in (80, 81)
    assert r.flags == ref.FLAG_FULL_SEARCH | ref.FLAG_RATE_LIMIT
    assert r.delta == pytest.approx(-VF.max_steer_rate * 0.01)  # from 0, steering right


@pytest.mark.parametrize("vx,flag", [(0.1, ref.FLAG_BELOW_ENGAGE), (-2.0, ref.FLAG_REVERSE)])
def test_cycle_holds_below_engage_and_in_reverse(vx, flag):
    ctx = ref.Context(last_delta=0.05)
    st = ref.quantise_state(500000.0 + 40.0, 200000.5, 0.0, vx, 0.0, 0.0)
    r = _run(st, ctx)
    assert r.flags & flag and r.flags & ref.HOLD_FLAGS == flag
    assert r.delta == 0.05 and ctx.last_delta == 0.05
    assert r.e[0] == pytest.approx(0.5)  # errors still computed for a monitor


def test_cycle_bad_input():
    ctx = ref.Context(last_delta=0.02)
    r = _run(ref.State(0, 0, float("nan"), 5.0, 0.0, 0.0), ctx)
    assert r.flags == ref.FLAG_BAD_INPUT and r.delta == 0.02
    r = _run(ref.quantise_state(500040.0, 200000.0, 0.0, 5.0, 0.0, 0.0), ctx, dt=0.0)
    assert r.flags & ref.FLAG_BAD_INPUT and r.delta == 0.02


def test_cycle_path_end_flag():
    st = ref.quantise_state(500000.0 - 5.0, 200000.0, 0.0, 5.0, 0.0, 0.0)
    assert _run(st).flags & ref.FLAG_PATH_END
    st = ref.quantise_state(500000.0 + 50.0, 200000.0, 0.0, 5.0, 0.0, 0.0)
    assert not _run(st).flags & ref.FLAG_PATH_END


def test_vehicle_file_values_and_errors(tmp_path):
    vf = vehicle.load(ROOT / "tables" / "sedan.toml")
    assert vf.chassis.m == 1412 and vf.chassis.cf == -110000 and vf.q == (1, 0, 1, 0)
    assert vf.method == "dare-actuator" and vf.actuator_delay == float(np.float32(0.03))
    assert vf.actuator_lag == float(np.float32(0.1))
    assert vf.max_feedback_lat_error == float(np.float32(0.3))
    assert vf.chassis.iz == float(np.float32(1536.7))  # stored as float32, as the C does
    assert vehicle.load(ROOT / "tables" / "sedan.toml", as_float32=False).chassis.iz == 1536.7
    text = (ROOT / "tables" / "sedan.toml").read_text()
    bad = tmp_path / "bad.toml"
    bad.write_text("\n".join(l for l in text.splitlines() if not l.startswith("iz")))
    with pytest.raises(vehicle.VehicleFileError, match="missing key 'iz'"):
        vehicle.load(bad)
    bad.write_text(text.replace('theta_ref      = "seed"', 'theta_ref = "north"'))
    with pytest.raises(vehicle.VehicleFileError, match="theta_ref"):
        vehicle.load(bad)


def _lead_by_frequency_response(ch, vx, w=1e-3):
    """vx × the group delay of e_d'' (the lateral acceleration on a straight) behind δ, from the
    error model's own A, B (lqr.error_model, not the closed form): −arg(H(jω))/ω at small ω."""
    A, B = lqr.error_model(ch, vx)
    A, B = np.asarray(A, dtype=float), np.asarray(B, dtype=float).ravel()
    H = A[1] @ np.linalg.solve(1j * w * np.eye(4) - A, B) + B[1]
    return -np.angle(H) / w * vx


@pytest.mark.parametrize("seed", range(4))
def test_response_lead_is_the_lateral_acceleration_group_delay(seed):
    """lat_target.h's lead: the oracle's frequency response, floored at 0, and 0 for an
    oversteering car at and above 0.8× its critical speed."""
    rng = np.random.default_rng(seed)
    seen = {"positive": 0, "floor": 0, "cut": 0}
    for _ in range(200):
        ch = lqr.Chassis(rng.uniform(1.0, 1.8), rng.uniform(1.0, 1.8), -rng.uniform(6e4, 2e5),
                         -rng.uniform(6e4, 2e5), rng.uniform(1000, 2500), rng.uniform(1200, 4500))
        vf = dataclasses.replace(VF, chassis=ch)
        vx = rng.uniform(0.5, 50.0)
        L = ch.a + ch.b
        K = ch.m / L * (ch.a / ch.cr - ch.b / ch.cf)
        got = ref.response_lead(vf, vx)
        if 1.0 + K * vx * vx / L <= ref.LEAD_MIN_FRACTION:
            assert got == 0.0
            seen["cut"] += 1
            continue
        want = _lead_by_frequency_response(ch, vx)
        assert got == pytest.approx(max(want, 0.0), rel=1e-5, abs=1e-6)
        seen["positive" if want > 0 else "floor"] += 1
    assert min(seen.values()) > 0, seen


def test_response_lead_of_the_sedan():
    """By hand (lat_target.h): A = 0.010304 s²/m, 1 + K·v²/L = 2.031 at 27.8 m/s."""
    vf = vehicle.load(ROOT / "tables" / "sedan.toml")
    assert ref.response_lead(vf, 27.8) == pytest.approx(2.026, abs=2e-3)
    assert ref.response_lead(vf, 10.0) == 0.0
