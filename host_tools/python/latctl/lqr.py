"""The lateral error model and its LQR gain, in float64, with scipy as the Riccati solver.

This is the oracle the C++ table generator is checked against, so it shares nothing with it:
the model is typed in from the issue's equations and the Riccati equations are scipy's.

State e = [e_d, ė_d, e_φ, ė_φ]; input δ (front-wheel angle, rad). Cornering stiffness is
negative (F = C·α), so B has a minus sign where textbooks with positive stiffness have none.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.linalg

METHODS = ("care", "dare")


@dataclass(frozen=True)
class Chassis:
    """The parameters of the single-track model (SI; cf, cr < 0)."""

    a: float
    b: float
    cf: float
    cr: float
    m: float
    iz: float


def error_model(ch: Chassis, vx: float) -> tuple[np.ndarray, np.ndarray]:
    """A (4×4) and B (4×1) of the error dynamics at speed vx > 0 (singular at vx = 0)."""
    if not vx > 0.0:
        raise ValueError(f"error model needs vx > 0, got {vx}")
    a, b, cf, cr, m, iz = ch.a, ch.b, ch.cf, ch.cr, ch.m, ch.iz
    A = np.array(
        [
            [0.0, 1.0, 0.0, 0.0],
            [0.0, (cf + cr) / (m * vx), -(cf + cr) / m, (a * cf - b * cr) / (m * vx)],
            [0.0, 0.0, 0.0, 1.0],
            [
                0.0,
                (a * cf - b * cr) / (iz * vx),
                -(a * cf - b * cr) / iz,
                (a * a * cf + b * b * cr) / (iz * vx),
            ],
        ]
    )
    B = np.array([[0.0], [-cf / m], [0.0], [-a * cf / iz]])
    return A, B


def zoh(A: np.ndarray, B: np.ndarray, ts: float) -> tuple[np.ndarray, np.ndarray]:
    """Zero-order-hold discretisation: expm([[A, B], [0, 0]]·ts) = [[Ad, Bd], [0, I]]."""
    n, p = A.shape[0], B.shape[1]
    aug = np.zeros((n + p, n + p))
    aug[:n, :n] = A
    aug[:n, n:] = B
    phi = scipy.linalg.expm(aug * ts)
    return phi[:n, :n], phi[:n, n:]


def gain(ch: Chassis, q: np.ndarray | list[float], r: float, vx: float,
         method: str = "care", ts: float = 0.01) -> np.ndarray:
    """K (shape (4,)) minimising ∫ eᵀQe + r·δ² (care) or Σ of it on the ZOH model (dare)."""
    A, B = error_model(ch, vx)
    Q = np.diag(np.asarray(q, dtype=float))
    R = np.array([[float(r)]])
    if method == "care":
        P = scipy.linalg.solve_continuous_are(A, B, Q, R)
        K = np.linalg.solve(R, B.T @ P)
    elif method == "dare":
        Ad, Bd = zoh(A, B, ts)
        P = scipy.linalg.solve_discrete_are(Ad, Bd, Q, R)
        K = np.linalg.solve(R + Bd.T @ P @ Bd, Bd.T @ P @ Ad)
    else:
        raise ValueError(f"method must be one of {METHODS}, got {method!r}")
    return K.ravel()


def riccati_residual(ch: Chassis, q, r: float, vx: float, method: str = "care",
                     ts: float = 0.01) -> float:
    """Relative residual ‖ARE(P)‖/‖P‖ of scipy's own solution (how far to trust the oracle)."""
    A, B = error_model(ch, vx)
    Q = np.diag(np.asarray(q, dtype=float))
    R = np.array([[float(r)]])
    if method == "care":
        P = scipy.linalg.solve_continuous_are(A, B, Q, R)
        res = A.T @ P + P @ A - P @ B @ np.linalg.solve(R, B.T @ P) + Q
    else:
        Ad, Bd = zoh(A, B, ts)
        P = scipy.linalg.solve_discrete_are(Ad, Bd, Q, R)
        res = (Ad.T @ P @ Ad - P
               - Ad.T @ P @ Bd @ np.linalg.solve(R + Bd.T @ P @ Bd, Bd.T @ P @ Ad) + Q)
    return float(np.linalg.norm(res) / np.linalg.norm(P))
