"""What the emulated vehicle reports to latctld: its true state, optionally with white
Gaussian noise (a GNSS/INS pose and wheel-speed/gyro signals)."""
from __future__ import annotations

import math
import random
from dataclasses import dataclass

from .bicycle import BicycleState


@dataclass(frozen=True)
class SensorNoise:
    """Standard deviations; all zero (the default) means exact measurements."""

    pos_m: float = 0.0
    heading_rad: float = 0.0
    speed_m_s: float = 0.0
    yaw_rate_rad_s: float = 0.0

    @classmethod
    def typical(cls) -> "SensorNoise":
        """An RTK-GNSS/INS-grade pose and automotive wheel-speed and gyro signals."""
        return cls(pos_m=0.01, heading_rad=0.002, speed_m_s=0.02, yaw_rate_rad_s=0.002)


@dataclass(frozen=True)
class Measurement:
    x_m: float
    y_m: float
    heading_rad: float  # wrapped to (−π, π]
    vx_m_s: float
    vy_m_s: float
    yaw_rate_rad_s: float
    # STEERING_STATUS and ADAS_REQUEST (the plant fills the angle; eps.EpsPlant the rest)
    road_wheel_angle_rad: float = 0.0
    driver_torque_nm: float = 0.0
    eps_state: int = 2              # EPS_STATE ACTIVE
    engage: bool = True             # ADAS_REQUEST.ENGAGE


def wrap_angle(a: float) -> float:
    """a wrapped to (−π, π]."""
    w = math.remainder(a, 2.0 * math.pi)
    return math.pi if w == -math.pi else w


class Sensors:
    def __init__(self, noise: SensorNoise = SensorNoise(), seed: int = 1) -> None:
        self.noise = noise
        self._rng = random.Random(seed)

    def _n(self, sigma: float) -> float:
        return self._rng.gauss(0.0, sigma) if sigma > 0.0 else 0.0

    def measure(self, s: BicycleState) -> Measurement:
        n = self.noise
        return Measurement(x_m=s.x_m + self._n(n.pos_m), y_m=s.y_m + self._n(n.pos_m),
                           heading_rad=wrap_angle(s.phi_rad + self._n(n.heading_rad)),
                           vx_m_s=s.vx_m_s + self._n(n.speed_m_s),
                           vy_m_s=s.vy_m_s + self._n(n.speed_m_s),
                           yaw_rate_rad_s=s.yaw_rate_rad_s + self._n(n.yaw_rate_rad_s))
