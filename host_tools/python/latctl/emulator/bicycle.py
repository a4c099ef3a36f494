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

    def _derivative(self, s: tuple[float, ...], delta: float, vx: float) -> tuple[float, ...]:
        _, _, phi, vy, r = s
        p = self.p
        c, si = math.cos(phi), math.sin(phi)
        alpha_f = math.atan2(vy + p.a_m * r, vx) - delta
        alpha_r = math.atan2(vy - p.b_m * r, vx)
        ff = p.cf_n_rad * alpha_f * math.cos(delta)
        fr = p.cr_n_rad * alpha_r
        return (vx * c - vy * si,
                vx * si + vy * c,
                r,
                (ff + fr) / p.m_kg - vx * r,
                (p.a_m * ff - p.b_m * fr) / p.iz_kg_m2)

    def step(self, dt_s: float, delta_rad: float, vx_m_s: float) -> None:
        """Advance by dt_s with δ and v_x held constant (one RK4 step; keep dt_s ≤ 2 ms)."""
        st = self.state
        st.vx_m_s = vx_m_s
        if vx_m_s < self.kinematic_below_m_s:
            self._step_kinematic(dt_s, delta_rad, vx_m_s)
            return
        s0 = (st.x_m, st.y_m, st.phi_rad, st.vy_m_s, st.yaw_rate_rad_s)
        k1 = self._derivative(s0, delta_rad, vx_m_s)
        k2 = self._derivative(tuple(a + 0.5 * dt_s * b for a, b in zip(s0, k1)), delta_rad, vx_m_s)
        k3 = self._derivative(tuple(a + 0.5 * dt_s * b for a, b in zip(s0, k2)), delta_rad, vx_m_s)
        k4 = self._derivative(tuple(a + dt_s * b for a, b in zip(s0, k3)), delta_rad, vx_m_s)
        s1 = [a + dt_s / 6.0 * (b + 2.0 * c + 2.0 * d + e)
              for a, b, c, d, e in zip(s0, k1, k2, k3, k4)]
        st.x_m, st.y_m, st.phi_rad, st.vy_m_s, st.yaw_rate_rad_s = s1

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
