"""Closed loop: the float64 reference controller steering the emulator's nonlinear dynamic
bicycle (latctl.emulator.bicycle) around constant-radius paths.

With the curvature feedforward the steady-state lateral error vanishes (the linear theory says
exactly 0; the nonlinear plant, the 0.5 m point spacing and mm pose quantisation leave well
under 2 mm); without it the feedback alone needs a standing e_d of several centimetres to
produce the steady steering angle. Also: the issue's A, B agree with the plant's own
linearisation, so the model the gains are solved for is the vehicle being driven.
"""

import math
import subprocess
from pathlib import Path

import numpy as np
import pytest

from latctl import lqr, paths, reference as ref, vehicle
from latctl.emulator.bicycle import BicycleModel, BicycleParams, BicycleState

ROOT = Path(__file__).resolve().parents[2]
SEDAN_TOML = ROOT / "tables" / "sedan-lecture.toml"  # preview 0: the pure algorithm
VF = vehicle.load(SEDAN_TOML)
DT = 0.01      # controller period (s)
SUBSTEPS = 5   # plant RK4 steps per controller period


STEP = ROOT / "build" / "bin" / "latctl-step"
TABLE = ROOT / "build" / "tables" / "sedan-lecture.bin"


def drive_circle(radius: float, speed: float, use_ff: bool, controller=None) -> np.ndarray:
    """Drive 85 % of a left circle from a start on the path; (cycles, 4) errors. The
    controller is the reference (exact scipy K) unless `controller(state) -> (δ, e)` is given."""
    traj = ref.Trajectory.from_map(paths.circle(radius, ds=0.5, turns=0.9).as_array())
    K = lqr.gain(VF.chassis, VF.q, VF.r, speed)
    plant = BicycleModel(BicycleParams.from_vehicle_file(SEDAN_TOML),
                         BicycleState(0.0, 0.0, 0.0, speed, 0.0, 0.0))
    ctx = ref.Context()
    out = []
    for _ in range(int(0.85 * 2 * math.pi * radius / speed / DT)):
        s = plant.state
        st = ref.quantise_state(s.x_m, s.y_m, s.phi_rad, speed, s.vy_m_s, s.yaw_rate_rad_s)
        if controller is None:
            r = ref.cycle(ctx, VF, lambda _v: K, traj, st, DT, use_feedforward=use_ff)
            assert not r.flags & ref.HOLD_FLAGS
            delta, e = r.delta, r.e
        else:
            delta, e = controller(st)
        out.append(e)
        for _ in range(SUBSTEPS):
            plant.step(DT / SUBSTEPS, delta, speed)
    return np.array(out)


def test_c_core_in_the_loop(tmp_path):
    """The same circle driven by the C core: latctl-step kept running, one state row in and
    one result row out per cycle (line-buffered through stdbuf)."""
    if not (STEP.exists() and TABLE.exists()):
        pytest.fail("build/bin/latctl-step or build/tables/sedan.bin missing: run `make`")
    radius, speed = 80.0, 15.0
    csv = tmp_path / "circle.csv"
    paths.write_csv(csv, paths.circle(radius, ds=0.5, turns=0.9))
    proc = subprocess.Popen(["stdbuf", "-oL", str(STEP), "--vehicle", str(SEDAN_TOML),
                             "--table", str(TABLE), "--traj", str(csv)],
                            stdin=subprocess.PIPE, stdout=subprocess.PIPE, text=True, bufsize=1)
    try:
        proc.stdin.write("x,y,phi,vx,vy,yaw_rate\n")
        assert proc.stdout.readline().startswith("delta,")

        def c_core(st: ref.State):
            proc.stdin.write(f"{st.x_mm / 1000:.3f},{st.y_mm / 1000:.3f},{st.phi:.9g},"
                             f"{st.vx:.9g},{st.vy:.9g},{st.yaw_rate:.9g}\n")
            proc.stdin.flush()
            row = [float(v) for v in proc.stdout.readline().split(",")]
            assert int(row[12]) & int(ref.HOLD_FLAGS) == 0
            return row[0], np.array(row[2:6])

        with_c = drive_circle(radius, speed, True, c_core)
    finally:
        proc.stdin.close()
        proc.wait(timeout=10)
    assert proc.returncode == 0
    with_ref = drive_circle(radius, speed, True)
    tail = slice(len(with_c) // 2, None)
    assert abs(with_c[tail, 0].mean()) < 0.5e-3 and np.max(np.abs(with_c[tail, 0])) < 2e-3
    # the two closed loops stay together: the table's interpolated K differs from the exact
    # one by < 1e-4 relative, float32 by ~1e-7, and the loop is stable, so these do not grow;
    # single samples may differ by the 1 mm pose quantum where the two plants straddle a
    # rounding boundary
    diff = np.abs(with_c[:, 0] - with_ref[:, 0])
    print(f"C vs reference closed loop: e_d differs by max {diff.max():.2e} m, "
          f"median {np.median(diff):.2e} m")
    assert np.max(diff) < 1.2e-3 and np.median(diff) < 1e-5


@pytest.mark.parametrize("radius,speed", [(80.0, 15.0), (40.0, 10.0), (200.0, 25.0)])
def test_feedforward_removes_steady_state_lateral_error(radius, speed):
    with_ff = drive_circle(radius, speed, use_ff=True)
    without = drive_circle(radius, speed, use_ff=False)
    tail = slice(len(with_ff) // 2, None)  # after the entry transient
    assert abs(with_ff[tail, 0].mean()) < 0.5e-3
    assert np.max(np.abs(with_ff[tail, 0])) < 2e-3
    # without feedforward the car settles at a standing offset, on the outside of the turn
    assert without[tail, 0].mean() < -0.05
    assert np.ptp(without[tail, 0]) < 0.01  # steady, not oscillating


def test_error_model_is_the_plants_linearisation():
    """Finite differences of the nonlinear plant around straight driving: ė ≈ A·e + B·δ."""
    vx = 12.0
    A, B = lqr.error_model(VF.chassis, vx)
    params = BicycleParams.from_vehicle_file(SEDAN_TOML)
    h = 1e-5  # time step of the difference quotient
    eps = 1e-4  # size of each perturbation (linearisation error O(eps²))
    straight = np.array([[0.0, 0.0, 0.0, 0.0], [1000.0, 0.0, 0.0, 0.0]])

    def errors(s: BicycleState) -> np.ndarray:
        e, _, _ = ref.errors(straight[0], s.x_m, s.y_m, s.phi_rad, vx, s.vy_m_s,
                             s.yaw_rate_rad_s, "seed")
        return e

    # plant states (y, φ, v_y, φ̇) map to e = (y, v_y + vx·φ, φ, φ̇) at first order
    cases = [np.array(c) * eps for c in np.eye(4)] + [np.zeros(4)]
    for e0 in cases:
        for delta in (0.0, eps):
            y, phi = e0[0], e0[2]
            vy = e0[1] - vx * phi
            st = BicycleState(10.0, y, phi, vx, vy, e0[3])
            m = BicycleModel(params, BicycleState(**vars(st)), kinematic_below_m_s=0.0)
            m.step(h, delta, vx)
            de = (errors(m.state) - errors(st)) / h
            expected = A @ errors(st) + B[:, 0] * delta
            scale = np.abs(A) @ np.abs(errors(st)) + np.abs(B[:, 0]) * delta + 1e-12
            assert np.all(np.abs(de - expected) <= 1e-3 * scale + 1e-6), (e0, delta, de, expected)


# ---------------------------------------------------------------- the dare-actuator law
#
# The reference's dare-actuator cycle (gains solved here by tests/python/augmented_tables.py
# with scipy, from the spec's augmented model) steering the same bicycle through an EPS that
# really has the modelled transport delay and first-order lag (integrated here at the plant's
# 2 ms steps): on a circle the steady-state targets and the latency preview leave no standing
# offset, and engaging in the curve 0.7 m off converges without a growing oscillation.

import augmented_tables as at  # noqa: E402

SEDAN_EPS = at.Vehicle(1.015, 1.895, -110000.0, -110000.0, 1412.0, 1536.7, 0.03, 0.1)


def drive_aug(radius: float, speed: float, offset: float, seconds: float,
              steady_start: bool) -> np.ndarray:
    """A left circle driven by the reference's dare-actuator cycle through a delayed, lagging
    EPS; the car starts `offset` m inside (left of) the path, cornering in its steady turn
    with the wheel at the circle's angle when `steady_start`. Returns (cycles, 4) errors."""
    v = SEDAN_EPS
    vf = at.controller_view(v, DT, preview_time=0.0, theta_ref="seed", engage_speed=0.3,
                            max_steer=0.6, max_steer_rate=0.4, max_feedback_lat_error=0.3)
    gains: dict[float, np.ndarray] = {}

    def gain(vx: float) -> np.ndarray:
        key = round(vx, 2)
        if key not in gains:
            gains[key] = at.design(v, key, DT, [1.0, 0.0, 1.0, 0.0], 0.1)
        return gains[key]

    traj = ref.Trajectory.from_map(paths.circle(radius, ds=0.5, turns=0.95).as_array())
    delta_ss, _ = ref.steady_state(vf, speed, 1.0 / radius)
    params = BicycleParams(a_m=v.a, b_m=v.b, cf_n_rad=v.cf, cr_n_rad=v.cr, m_kg=v.m,
                           iz_kg_m2=v.iz)
    # the linear model's steady turn at this speed (slip vy = −e_φ_ss·vx, yaw rate vx/R)
    _, e_phi_ss = ref.steady_state(vf, speed, 1.0 / radius)
    start = BicycleState(0.0, offset, 0.0, speed, -e_phi_ss * speed if steady_start else 0.0,
                         speed / radius if steady_start else 0.0)
    plant = BicycleModel(params, start)
    wheel = delta_ss if steady_start else 0.0
    ctx = ref.Context()
    ref.hold(ctx, wheel)
    h = DT / SUBSTEPS
    sent: list[tuple[float, float]] = [(-1.0, wheel)]  # (time sent, command)
    out = []
    for k in range(int(seconds / DT)):
        s = plant.state
        st = ref.quantise_state(s.x_m, s.y_m, s.phi_rad, speed, s.vy_m_s, s.yaw_rate_rad_s)
        r = ref.cycle(ctx, vf, gain, traj, st, DT)
        assert not r.flags & ref.HOLD_FLAGS
        out.append(r.e)
        sent.append((k * DT, r.delta))
        for j in range(SUBSTEPS):
            t = k * DT + j * h
            w = [u for (ts_, u) in sent if ts_ + v.delay <= t + 1e-12][-1]
            wheel += (w - wheel) * (1.0 - math.exp(-h / v.lag))
            plant.step(h, wheel, speed)
    return np.array(out)


@pytest.mark.parametrize("radius,speed", [(50.0, 15.0), (120.0, 25.0), (400.0, 33.0)])
def test_dare_actuator_circle_has_no_steady_offset(radius, speed):
    e = drive_aug(radius, speed, 0.0, 12.0, steady_start=True)
    tail = e[len(e) // 2:, 0]
    print(f"R {radius} m at {speed} m/s: steady max|e_d| {np.max(np.abs(tail)):.2e} m")
    assert np.max(np.abs(tail)) <= 3e-3


def test_dare_actuator_engages_on_the_curve_and_converges():
    """R = 50 m at 15 m/s, engaged 0.7 m inside the curve while cornering (the issue's case
    that grew into a fault with the lecture's law): the e_d-clamped, rate-limited increment
    law brings it in without a growing oscillation."""
    e = drive_aug(50.0, 15.0, 0.7, 10.0, steady_start=True)[:, 0]
    assert np.max(np.abs(e)) <= 0.75  # no overshoot beyond the start
    peaks = [np.max(np.abs(e[int(i / DT):int((i + 1) / DT)])) for i in range(10)]
    print("per-second max|e_d|:", " ".join(f"{p:.3f}" for p in peaks))
    assert all(b <= a + 1e-3 for a, b in zip(peaks[1:], peaks[2:]))  # shrinking, not growing
    assert peaks[-1] <= 0.01
