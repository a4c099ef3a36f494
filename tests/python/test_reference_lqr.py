"""The Python LQR oracle itself: scipy's Riccati solutions, the ZOH model, the gain's structure.

Each check uses a fact that does not come from the code under test: the Riccati residual,
closed-loop stability, Kalman's return-difference identity, numerical integration for the ZOH
matrices, and the continuous limit of the discrete problem.
"""

from pathlib import Path

import numpy as np
import pytest

from latctl import lqr, vehicle

ROOT = Path(__file__).resolve().parents[2]
SEDAN = vehicle.load(ROOT / "tables" / "sedan.toml")
SPEEDS = [0.01, 0.1, 0.5, 1.0, 3.0, 7.3, 15.0, 30.0, 50.0]


@pytest.mark.parametrize("method", ("care", "dare"))  # the 4-state ones (dare-actuator:
@pytest.mark.parametrize("vx", SPEEDS)                  # tests/python/test_actuator_design.py)
def test_riccati_residual_and_stability(method, vx):
    ch = SEDAN.chassis
    assert lqr.riccati_residual(ch, SEDAN.q, SEDAN.r, vx, method, SEDAN.ts) < 1e-9
    A, B = lqr.error_model(ch, vx)
    K = lqr.gain(ch, SEDAN.q, SEDAN.r, vx, method, SEDAN.ts).reshape(1, 4)
    if method == "care":
        assert np.max(np.linalg.eigvals(A - B @ K).real) < 0
    else:
        Ad, Bd = lqr.zoh(A, B, SEDAN.ts)
        assert np.max(np.abs(np.linalg.eigvals(Ad - Bd @ K))) < 1


@pytest.mark.parametrize("vx", SPEEDS)
def test_care_lateral_gain_is_sqrt_q1_over_r(vx):
    # Kalman's identity |1 + K(jωI−A)⁻¹B|² = 1 + Σ q_i|G_i(jω)|²/r: at ω → 0 both sides are
    # dominated by the double integrator from δ to e_d, so k1² = q1/r whatever the speed
    K = lqr.gain(SEDAN.chassis, SEDAN.q, SEDAN.r, vx, "care")
    assert K[0] == pytest.approx(np.sqrt(SEDAN.q[0] / SEDAN.r), rel=1e-7)


def test_gain_responds_to_weights():
    ch = SEDAN.chassis
    soft = lqr.gain(ch, [1, 1, 1, 1], 10.0, 10.0)
    stiff = lqr.gain(ch, [1, 1, 1, 1], 1.0, 10.0)
    assert np.all(np.abs(stiff) > np.abs(soft))  # cheaper steering: larger gains


def test_zoh_matches_numerical_integration():
    A, B = lqr.error_model(SEDAN.chassis, 5.0)
    ts = 0.01
    Ad, Bd = lqr.zoh(A, B, ts)
    # integrate ẋ = A x + B u with u = 1 and x(0) = each unit vector, RK4 with 1000 steps
    n = 1000
    h = ts / n

    def f(x, u):
        return A @ x + B[:, 0] * u

    def flow(x0, u):
        x = x0.copy()
        for _ in range(n):
            k1 = f(x, u)
            k2 = f(x + h / 2 * k1, u)
            k3 = f(x + h / 2 * k2, u)
            k4 = f(x + h * k3, u)
            x = x + h / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
        return x

    Ad_num = np.column_stack([flow(np.eye(4)[i], 0.0) for i in range(4)])
    Bd_num = flow(np.zeros(4), 1.0)
    np.testing.assert_allclose(Ad, Ad_num, rtol=0, atol=1e-10)
    np.testing.assert_allclose(Bd[:, 0], Bd_num, rtol=0, atol=1e-10)


def test_dare_tends_to_care_as_ts_shrinks():
    ch = SEDAN.chassis
    Kc = lqr.gain(ch, SEDAN.q, SEDAN.r, 10.0, "care")
    errs = []
    for ts in (1e-2, 1e-3, 1e-4):
        Kd = lqr.gain(ch, SEDAN.q, SEDAN.r, 10.0, "dare", ts)
        errs.append(np.max(np.abs(Kd - Kc)) / np.max(np.abs(Kc)))
    # a discrete cost Σ(...) without the ts factor equals ∫(...)/ts: first-order convergence
    assert errs[0] > errs[1] > errs[2] and errs[2] < 2e-3, errs


def test_error_model_refuses_standstill_and_reverse():
    for vx in (0.0, -1.0, float("nan")):
        with pytest.raises(ValueError):
            lqr.error_model(SEDAN.chassis, vx)
