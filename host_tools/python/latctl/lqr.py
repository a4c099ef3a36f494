"""The lateral error model and its LQR gain, in float64, with scipy as the Riccati solver.

This is the oracle the C++ table generator is checked against, so it shares nothing with it:
the model is typed in from the issue's equations and the Riccati equations are scipy's.

State e = [e_d, ė_d, e_φ, ė_φ]; input δ (front-wheel angle, rad). Cornering stiffness is
negative (F = C·α), so B has a minus sign where textbooks with positive stiffness have none.

The actuator-aware design ("dare-actuator", docs: tables/README.md): the road-wheel angle δ lags
the command u by a first-order τ after a transport delay D. z = [e, δ], ż = Ac z + Bc u(t − D);
sampled exactly at ts with D = m·ts + θ (a ZOH input switching θ into each period), augmented
with the commands already sent c = [u[k−1] … u[k−nd]] and driven by the increment Δu. The
certificate functions below close the loop of that plant (true D, τ, cf, cr, possibly
perturbed) with the controller latctl runs, and measure its spectral radius, delay margin and
cornering-stiffness range.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.linalg

METHODS = ("care", "dare", "dare-actuator")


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
         method: str = "care", ts: float = 0.01, delay: float = 0.0,
         lag: float = 0.1) -> np.ndarray:
    """K minimising ∫ eᵀQe + r·δ² (care), Σ of it on the ZOH model (dare), shape (4,); or, for
    dare-actuator, Σ (eᵀQe + r·(Δu/ts)²)·ts on the actuator-augmented model, shape (5 + nd,)."""
    Q = np.diag(np.asarray(q, dtype=float))
    R = np.array([[float(r)]])
    if method == "care":
        A, B = error_model(ch, vx)
        P = scipy.linalg.solve_continuous_are(A, B, Q, R)
        K = np.linalg.solve(R, B.T @ P)
    elif method == "dare":
        A, B = error_model(ch, vx)
        Ad, Bd = zoh(A, B, ts)
        P = scipy.linalg.solve_discrete_are(Ad, Bd, Q, R)
        K = np.linalg.solve(R + Bd.T @ P @ Bd, Bd.T @ P @ Ad)
    elif method == "dare-actuator":
        F, G = augmented_model(ch, vx, ts, delay, lag)
        Qd = np.zeros_like(F)
        Qd[:4, :4] = Q * ts
        Rd = R / ts
        P = scipy.linalg.solve_discrete_are(F, G, Qd, Rd)
        K = np.linalg.solve(Rd + G.T @ P @ G, G.T @ P @ F)
    else:
        raise ValueError(f"method must be one of {METHODS}, got {method!r}")
    return K.ravel()


# ---- the actuator ----------------------------------------------------------------------------

def delay_split(delay: float, ts: float) -> tuple[int, float, int]:
    """(m, θ, nd): D = m·ts + θ with 0 ≤ θ < ts, nd = max(⌈D/ts⌉, 1) history states. A D within
    1e-6 periods of whole periods is exactly that many (float32 0.03 / 0.01 is 3 periods)."""
    periods = delay / ts
    if abs(periods - round(periods)) <= 1e-6:
        m, theta = int(round(periods)), 0.0
    else:
        m = int(np.floor(periods))
        theta = delay - m * ts
    return m, theta, max(m + (1 if theta > 0.0 else 0), 1)


def actuated_model(ch: Chassis, vx: float, lag: float) -> tuple[np.ndarray, np.ndarray]:
    """Ac (5×5), Bc (5,) of z = [e, δ] with δ̇ = (u − δ)/τ."""
    A, B = error_model(ch, vx)
    Ac = np.block([[A, B], [np.zeros((1, 4)), np.array([[-1.0 / lag]])]])
    Bc = np.zeros(5)
    Bc[4] = 1.0 / lag
    return Ac, Bc


def _hold(Ac: np.ndarray, Bc: np.ndarray, t: float) -> tuple[np.ndarray, np.ndarray]:
    """e^{Ac t} and ∫0^t e^{Ac s} ds Bc (Van Loan: one exponential of a block matrix)."""
    n = len(Bc)
    M = np.zeros((n + 1, n + 1))
    M[:n, :n] = Ac * t
    M[:n, n] = Bc * t
    E = scipy.linalg.expm(M)
    return E[:n, :n], E[:n, n]


def delayed_zoh(Ac: np.ndarray, Bc: np.ndarray, ts: float, delay: float):
    """(Φ, Γ0, Γ1, m): z[k+1] = Φ z[k] + Γ0 u[k−m] + Γ1 u[k−m−1]. Over a period the input is
    u[k−m−1] for the first θ and u[k−m] for the remaining ts − θ."""
    m, theta, _ = delay_split(delay, ts)
    E_late, G0 = _hold(Ac, Bc, ts - theta)
    E_early, I_early = _hold(Ac, Bc, theta)
    return E_late @ E_early, G0, E_late @ I_early, m


def augmented_model(ch: Chassis, vx: float, ts: float, delay: float, lag: float):
    """(F, G) of x = [z (5), u[k−1] … u[k−nd]] with input Δu[k] = u[k] − u[k−1]."""
    Phi, G0, G1, m = delayed_zoh(*actuated_model(ch, vx, lag), ts, delay)
    nd = delay_split(delay, ts)[2]
    n = 5 + nd
    # u[k−j] as (row over x, coefficient of Δu): u[k] = c0 + Δu, u[k−j] = c_{j−1}
    def command(j: int) -> tuple[np.ndarray, float]:
        row = np.zeros(n)
        row[5 + max(j - 1, 0)] = 1.0
        return row, (1.0 if j == 0 else 0.0)
    F = np.zeros((n, n))
    G = np.zeros((n, 1))
    F[:5, :5] = Phi
    _, theta, _ = delay_split(delay, ts)
    for j, gamma in ((m, G0), (m + 1, G1)) if theta > 0.0 else ((m, G0),):
        row, du = command(j)
        F[:5] += np.outer(gamma, row)
        G[:5, 0] += gamma * du
    F[5, 5], G[5, 0] = 1.0, 1.0
    F[6:, 5:n - 1] += np.eye(nd - 1)
    return F, G


def actuator_coefficients(ts: float, lag: float, delay: float) -> tuple[float, float, float, int]:
    """(φ, g0, g1, m) of the road-wheel angle alone: δ[k+1] = φδ[k] + g0 u[k−m] + g1 u[k−m−1]."""
    m, theta, _ = delay_split(delay, ts)
    return (np.exp(-ts / lag), 1.0 - np.exp(-(ts - theta) / lag),
            np.exp(-(ts - theta) / lag) * (1.0 - np.exp(-theta / lag)), m)


# ---- the stability certificate -----------------------------------------------------------------

DELAY_CAP = 1.0          # s: a delay margin of this means "at least"
DELAY_STEP = 0.005       # s: first scan step, and the smallest
DELAY_GROWTH = 0.1       # later steps are 10 % of the delay reached
DELAY_RESOLUTION = 1e-4  # s, the bisection's final bracket
STIFFNESS_CAP = 10.0     # the factor is scanned over [1/10, 10]
STIFFNESS_PER_DECADE = 20
STIFFNESS_RESOLUTION = 1e-4


@dataclass(frozen=True)
class Loop:
    """What the certificate closes the loop with: the table's problem at one speed."""

    chassis: Chassis
    method: str
    ts: float
    delay: float
    lag: float
    K: np.ndarray  # (4,) or (5 + nd,)


def loop_matrix(loop: Loop, vx: float, stiffness: float = 1.0, extra_delay: float = 0.0):
    """The closed-loop transition matrix. State: the plant's z (5; cf, cr × stiffness, delay +
    extra_delay), then for dare-actuator the controller's estimate δ̂, then the commands sent
    u[k−1] … u[k−nb]. The controller: u = −K e (care, dare); u[k] = u[k−1] − K·[e, δ̂, u[k−1] …
    u[k−nd]] with δ̂ propagated from its commands by the nominal φ, g0, g1, m (dare-actuator)."""
    ch = Chassis(loop.chassis.a, loop.chassis.b, loop.chassis.cf * stiffness,
                 loop.chassis.cr * stiffness, loop.chassis.m, loop.chassis.iz)
    Phi, G0, G1, m_true = delayed_zoh(*actuated_model(ch, vx, loop.lag), loop.ts,
                                      loop.delay + extra_delay)
    aware = loop.method == "dare-actuator"
    phi_c, g0_c, g1_c, m_c = actuator_coefficients(loop.ts, loop.lag, loop.delay)
    nd = len(loop.K) - 5 if aware else 0
    first = 6 if aware else 5            # index of u[k−1]
    nb = max(nd, m_true + 2, m_c + 2 if aware else 1)
    n = first + nb
    u_now = np.zeros(n)                  # u[k] as a row over the state
    u_now[:4] = -loop.K[:4]
    if aware:
        u_now[5] = -loop.K[4]
        u_now[first:first + nd] -= loop.K[5:]
        u_now[first] += 1.0

    def sent(j: int) -> np.ndarray:      # u[k−j]
        if j == 0:
            return u_now
        e = np.zeros(n)
        e[first + j - 1] = 1.0
        return e

    M = np.zeros((n, n))
    M[:5, :5] = Phi
    M[:5] += np.outer(G0, sent(m_true)) + np.outer(G1, sent(m_true + 1))
    if aware:
        M[5, 5] += phi_c
        M[5] += g0_c * sent(m_c) + g1_c * sent(m_c + 1)
    M[first] = u_now
    M[first + 1:, first:n - 1] += np.eye(nb - 1)
    return M


def spectral_radius(loop: Loop, vx: float, stiffness: float = 1.0,
                    extra_delay: float = 0.0) -> float:
    return float(np.max(np.abs(np.linalg.eigvals(loop_matrix(loop, vx, stiffness, extra_delay)))))


def _bisect(stable: float, unstable: float, is_unstable, geometric: bool) -> float:
    """Halve [stable, unstable] (geometrically: in log) until its width is the resolution;
    return the unstable end."""
    while (abs(unstable / stable - 1.0) > STIFFNESS_RESOLUTION if geometric
           else unstable - stable > DELAY_RESOLUTION):
        mid = np.sqrt(stable * unstable) if geometric else 0.5 * (stable + unstable)
        if is_unstable(mid):
            unstable = mid
        else:
            stable = mid
    return unstable


def delay_margin(loop: Loop, vx: float) -> float:
    """Smallest extra delay (s) with ρ ≥ 1: scan d = 5 ms, then d += max(5 ms, d/10) up to 1 s,
    bisect the first unstable step to 0.1 ms; DELAY_CAP if none."""
    def unstable(d: float) -> bool:
        return spectral_radius(loop, vx, 1.0, d) >= 1.0
    last, d = 0.0, DELAY_STEP
    while last < DELAY_CAP:
        if unstable(d):
            return _bisect(last, d, unstable, geometric=False)
        last, d = d, min(d + max(DELAY_STEP, DELAY_GROWTH * d), DELAY_CAP)
    return DELAY_CAP


def stiffness_range(loop: Loop, vx: float) -> tuple[float, float]:
    """(low, high): the first common factor on cf, cr below / above 1 with ρ ≥ 1, from a
    geometric scan (20 per decade) to 1/10 and 10, bisected to 1e-4 relative; the scan's end
    when none."""
    def unstable(s: float) -> bool:
        return spectral_radius(loop, vx, s, 0.0) >= 1.0
    out = []
    for sign in (-1, 1):
        last, found = 1.0, STIFFNESS_CAP ** sign
        for i in range(1, STIFFNESS_PER_DECADE + 1):
            s = 10.0 ** (sign * i / STIFFNESS_PER_DECADE)
            if unstable(s):
                found = _bisect(last, s, unstable, geometric=True)
                break
            last = s
        out.append(found)
    return out[0], out[1]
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


# ---- the robust design's path and corners (the oracle of host_tools/table/robust_design) ------

def path_weights(q, r: float, lam: float) -> tuple[np.ndarray, float]:
    """The yaw-damping path from (q, r): q4 + λ·q3 and r·(1 + λ) (λ in s²)."""
    q = np.asarray(q, dtype=float).copy()
    q[3] += lam * q[2]
    return q, float(r) * (1.0 + lam)


def corner_radius(loop: Loop, vx: float, extra_delay: float,
                  stiffness: tuple[float, float]) -> float:
    """The largest ρ over the corners: extra_delay more plant delay with the stiffness factor at
    stiffness[0], 1 and stiffness[1]."""
    return max(spectral_radius(loop, vx, s, extra_delay) for s in (stiffness[0], 1.0, stiffness[1]))
