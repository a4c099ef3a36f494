"""The steering actuator between latctld's STEERING_CMD and the road wheels, like a real EPS.

command ─► transport delay ─► first-order lag (time constant τ) ─► rate limit ─► angle limit ─► δ

By default the EPS is the one the vehicle file declares (`from_vehicle`: actuator_delay,
actuator_lag, max_steer_rate, max_steer); the dataclass defaults are the sedan's (road-wheel
angle): 30 ms delay, τ = 0.1 s, 0.4 rad/s, 0.6 rad. When the command is
not ACTIVE the actuator keeps following its last active target: a released EPS would hand the
wheel back to the driver, whom this emulator does not model, and holding keeps the test honest
(a controller that leaves ACTIVE must not have left a wild angle behind).
"""
from __future__ import annotations

import math
from collections import deque
from dataclasses import dataclass

from ..vehicle import VehicleFile


@dataclass(frozen=True)
class ActuatorParams:
    delay_s: float = 0.030
    lag_s: float = 0.100
    max_rate_rad_s: float = 0.4
    max_angle_rad: float = 0.6

    @classmethod
    def from_vehicle(cls, vf: VehicleFile) -> "ActuatorParams":
        """The EPS a vehicle file declares."""
        return cls(delay_s=vf.actuator_delay, lag_s=vf.actuator_lag,
                   max_rate_rad_s=vf.max_steer_rate, max_angle_rad=vf.max_steer)


class ActuatorModel:
    """Road-wheel angle δ(t) for a sequence of timestamped commands."""

    def __init__(self, params: ActuatorParams = ActuatorParams(), delta0_rad: float = 0.0) -> None:
        self.p = params
        self.delta_rad = delta0_rad
        self._target_rad = delta0_rad
        self._pending: deque[tuple[float, float]] = deque()  # (time it takes effect, angle)

    def command(self, t_s: float, angle_rad: float) -> None:
        """A command received at t_s; it reaches the lag stage at t_s + delay."""
        self._pending.append((t_s + self.p.delay_s, angle_rad))

    def step(self, t_s: float, dt_s: float) -> float:
        """Advance from t_s to t_s + dt_s; returns the mean δ over the step (for the vehicle)."""
        while self._pending and self._pending[0][0] <= t_s + 1e-7:
            self._target_rad = self._pending.popleft()[1]
        start = self.delta_rad
        if self.p.lag_s > 0.0:
            free = self._target_rad + (start - self._target_rad) * math.exp(-dt_s / self.p.lag_s)
        else:
            free = self._target_rad
        max_step = self.p.max_rate_rad_s * dt_s
        moved = min(max(free - start, -max_step), max_step)
        lim = self.p.max_angle_rad
        self.delta_rad = min(max(start + moved, -lim), lim)
        return 0.5 * (start + self.delta_rad)
