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
