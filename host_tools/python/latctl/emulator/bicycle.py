"""Dynamic single-track ("bicycle") model of the emulated vehicle, integrated with RK4.

States: map pose x, y (m), heading φ (rad, CCW from +x), body-frame lateral speed v_y (m/s,
positive left) and yaw rate φ̇ (rad/s). The longitudinal speed v_x is an input (the scenario's
speed profile), because latctl only steers.

Tyres are linear in the slip angle with this project's sign convention (cornering stiffness
negative, F = C·α):  α_f = atan((v_y + a·φ̇)/v_x) − δ,  α_r = atan((v_y − b·φ̇)/v_x),
    m·(v̇_y + v_x·φ̇) = F_f·cos δ + F_r,     I_z·φ̈ = a·F_f·cos δ − b·F_r.
The lateral dynamics are stiff at walking pace (their eigenvalues grow like 1/v_x), so below
`kinematic_below_m_s` the model switches to the kinematic bicycle (no tyre slip at the rear
axle), where the dynamic one has no meaning any more.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, replace
from pathlib import Path

from .. import vehicle


@dataclass(frozen=True)
class BicycleParams:
    """Physical parameters of the emulated vehicle (SI; cf, cr < 0)."""

    a_m: float = 1.015
    b_m: float = 1.895
    cf_n_rad: float = -110000.0
    cr_n_rad: float = -110000.0
    m_kg: float = 1412.0
    iz_kg_m2: float = 1536.7

    @property
    def wheelbase_m(self) -> float:
        return self.a_m + self.b_m

    @classmethod
    def from_vehicle_file(cls, path: str | Path) -> "BicycleParams":
        """The chassis of a latctl vehicle file (tables/*.toml)."""
        ch = vehicle.load(path).chassis
        return cls(a_m=ch.a, b_m=ch.b, cf_n_rad=ch.cf, cr_n_rad=ch.cr, m_kg=ch.m, iz_kg_m2=ch.iz)

    def scaled(self, cf: float = 1.0, cr: float = 1.0, m: float = 1.0,
               iz: float = 1.0) -> "BicycleParams":
        """A copy with stiffness/mass/inertia multiplied, to test robustness to model error."""
        return replace(self, cf_n_rad=self.cf_n_rad * cf, cr_n_rad=self.cr_n_rad * cr,
                       m_kg=self.m_kg * m, iz_kg_m2=self.iz_kg_m2 * iz)


def steady_turn(p: BicycleParams, vx_m_s: float, kappa_1_m: float) -> tuple[float, float, float]:
    """(v_y, φ̇, δ) of the linear-tyre model cornering steadily on curvature κ at v_x (v̇_y =
    φ̈ = 0): the axle forces carry m·v_x·φ̇ in the ratio b : a, each slip angle is F/C."""
    r = vx_m_s * kappa_1_m
    ff = p.m_kg * vx_m_s * r * p.b_m / p.wheelbase_m
    fr = p.m_kg * vx_m_s * r * p.a_m / p.wheelbase_m
    vy = vx_m_s * fr / p.cr_n_rad + p.b_m * r
    return vy, r, (vy + p.a_m * r) / vx_m_s - ff / p.cf_n_rad


@dataclass
class BicycleState:
    """One vehicle state; x, y in the map frame."""

    x_m: float = 0.0
    y_m: float = 0.0
    phi_rad: float = 0.0
    vx_m_s: float = 0.0
    vy_m_s: float = 0.0
    yaw_rate_rad_s: float = 0.0


class BicycleModel:
    """Integrates the vehicle over time for a given front-wheel angle and speed."""

    def __init__(self, params: BicycleParams, state: BicycleState | None = None,
                 kinematic_below_m_s: float = 1.0) -> None:
        self.p = params
        self.state = state if state is not None else BicycleState()
        self.kinematic_below_m_s = kinematic_below_m_s

    def _derivative(self, phi: float, vy: float, r: float, delta: float, vx: float
                    ) -> tuple[float, float, float, float, float]:
        """(ẋ, ẏ, φ̇, v̇_y, φ̈) at one state."""
        p = self.p
        alpha_f = math.atan2(vy + p.a_m * r, vx) - delta
        alpha_r = math.atan2(vy - p.b_m * r, vx)
        ff = p.cf_n_rad * alpha_f * math.cos(delta)
        fr = p.cr_n_rad * alpha_r
        c, s = math.cos(phi), math.sin(phi)
        return (vx * c - vy * s, vx * s + vy * c, r, (ff + fr) / p.m_kg - vx * r,
                (p.a_m * ff - p.b_m * fr) / p.iz_kg_m2)

    def step(self, dt_s: float, delta_rad: float, vx_m_s: float) -> None:
        """Advance by dt_s with δ and v_x held constant (one RK4 step; keep dt_s ≤ 2 ms)."""
        st = self.state
        st.vx_m_s = vx_m_s
        if vx_m_s < self.kinematic_below_m_s:
            self._step_kinematic(dt_s, delta_rad, vx_m_s)
            return
        # written out (no vector helpers): this runs 500+ times per simulated second inside
        # a TCG virtual machine, where every Python operation counts
        d, v, h = delta_rad, vx_m_s, 0.5 * dt_s
        phi, vy, r = st.phi_rad, st.vy_m_s, st.yaw_rate_rad_s
        k1 = self._derivative(phi, vy, r, d, v)
        k2 = self._derivative(phi + h * k1[2], vy + h * k1[3], r + h * k1[4], d, v)
        k3 = self._derivative(phi + h * k2[2], vy + h * k2[3], r + h * k2[4], d, v)
        k4 = self._derivative(phi + dt_s * k3[2], vy + dt_s * k3[3], r + dt_s * k3[4], d, v)
        w = dt_s / 6.0
        st.x_m += w * (k1[0] + 2.0 * k2[0] + 2.0 * k3[0] + k4[0])
        st.y_m += w * (k1[1] + 2.0 * k2[1] + 2.0 * k3[1] + k4[1])
        st.phi_rad = phi + w * (k1[2] + 2.0 * k2[2] + 2.0 * k3[2] + k4[2])
        st.vy_m_s = vy + w * (k1[3] + 2.0 * k2[3] + 2.0 * k3[3] + k4[3])
        st.yaw_rate_rad_s = r + w * (k1[4] + 2.0 * k2[4] + 2.0 * k3[4] + k4[4])

    def _step_kinematic(self, dt_s: float, delta: float, vx: float) -> None:
        st = self.state
        p = self.p
        r = vx * math.tan(delta) / p.wheelbase_m
        vy = p.b_m * r  # the rear axle does not slip: lateral speed at the CoG is b·φ̇
        phi_mid = st.phi_rad + 0.5 * dt_s * r
        c, si = math.cos(phi_mid), math.sin(phi_mid)
        st.x_m += dt_s * (vx * c - vy * si)
        st.y_m += dt_s * (vx * si + vy * c)
        st.phi_rad += dt_s * r
        st.vy_m_s, st.yaw_rate_rad_s = vy, r
