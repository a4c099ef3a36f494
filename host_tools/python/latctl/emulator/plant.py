"""The emulated vehicle as a whole: bicycle model + actuator + sensors, advanced one control
period at a time with a fixed internal step (default 500 Hz, RK4)."""
from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field, replace

from .actuator import ActuatorModel, ActuatorParams
from .bicycle import BicycleModel, BicycleParams, BicycleState
from .sensors import Measurement, SensorNoise, Sensors

SpeedProfile = Callable[[float], float]
"""v_x (m/s) as a function of the scenario time (s)."""


@dataclass(frozen=True)
class Mismatch:
    """How the emulated car differs from the vehicle file the controller was made for: its mass
    and yaw inertia multiplied, and its EPS transport delay longer by extra_delay_s."""

    m: float = 1.0
    iz: float = 1.0
    extra_delay_s: float = 0.0

    def apply(self, vehicle: BicycleParams, actuator: ActuatorParams
              ) -> tuple[BicycleParams, ActuatorParams]:
        return (vehicle.scaled(m=self.m, iz=self.iz),
                replace(actuator, delay_s=actuator.delay_s + self.extra_delay_s))


@dataclass
class PlantConfig:
    vehicle: BicycleParams = field(default_factory=BicycleParams)
    actuator: ActuatorParams = field(default_factory=ActuatorParams)
    noise: SensorNoise = field(default_factory=SensorNoise)
    step_hz: float = 500.0  # RK4; the fastest mode (yaw at walking pace) is ~3 ms
    seed: int = 1


class Plant:
    """`delta0_rad`: the road-wheel angle (and the EPS's held target) at the start."""

    def __init__(self, cfg: PlantConfig, initial: BicycleState, speed: SpeedProfile,
                 delta0_rad: float = 0.0) -> None:
        if cfg.step_hz < 500.0:
            raise ValueError("the vehicle model needs at least 500 Hz")
        self.cfg = cfg
        self.t_s = 0.0
        self.speed = speed
        initial.vx_m_s = speed(0.0)
        self.bike = BicycleModel(cfg.vehicle, initial)
        self.act = ActuatorModel(cfg.actuator, delta0_rad)
        self.sensors = Sensors(cfg.noise, cfg.seed)

    @property
    def state(self) -> BicycleState:
        return self.bike.state

    @property
    def delta_rad(self) -> float:
        return self.act.delta_rad

    def measure(self) -> Measurement:
        """The sensors' sample plus the EPS's road-wheel angle (STEERING_STATUS)."""
        return replace(self.sensors.measure(self.bike.state),
                       road_wheel_angle_rad=self.act.delta_rad)

    def command(self, angle_rad: float) -> None:
        """A steering command received now."""
        self.act.command(self.t_s, angle_rad)

    def advance(self, dt_s: float) -> None:
        n = max(1, round(dt_s * self.cfg.step_hz))
        h = dt_s / n
        t0 = self.t_s
        for i in range(n):
            t = t0 + i * h  # not accumulated: the delay queue compares times
            delta = self.act.step(t, h)
            self.bike.step(h, delta, self.speed(t + 0.5 * h))
        self.t_s = t0 + dt_s
