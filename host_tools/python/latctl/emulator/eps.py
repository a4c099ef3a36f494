"""The EPS as the vehicle reports it (STEERING_STATUS) and the driver's switch (ADAS_REQUEST),
scripted per scenario: what a real car would show latctld beside its own steering.

- the road-wheel angle: the actuator's (plant.py), optionally with white Gaussian noise;
- EPS_STATE: ACTIVE unless a window says otherwise (NOT_READY, TEMP_FAULT, PERM_FAULT ...);
- the driver: hands off (0 N·m), a grab of N N·m for T s, or a fight — a torque against the
  command, `fight_nm_per_rad` per rad of commanded angle (at least the window's torque), as a
  driver holding the wheel straight against latctl;
- actuator faults: stuck (the wheel stays where it is, whatever it is told) or slowed (it moves
  at 1/factor of its speed);
- ENGAGE: 1 unless a window switches it off;
- the localisation: a pose jump (POSE_XY moved sideways by `left_m`, to the left of the
  vehicle's heading, for the window: a glitch of the GNSS/INS, the car itself does not move).
`EpsPlant` wraps a Plant with a script and is a Plant to drive.py (measure, command, advance,
state, delta_rad, t_s); windows are [t0, t1) in scenario seconds.
"""
from __future__ import annotations

import math
import random
from dataclasses import dataclass, replace

from .plant import Plant
from .sensors import Measurement

NOT_READY, READY, ACTIVE, TEMP_FAULT, PERM_FAULT = range(5)  # EPS_STATE (dbc VAL_ table)


@dataclass(frozen=True)
class Window:
    t0_s: float
    t1_s: float

    def holds(self, t: float) -> bool:
        return self.t0_s - 1e-9 <= t < self.t1_s - 1e-9


@dataclass(frozen=True)
class Grab(Window):
    """The driver's torque on the wheel, N·m (CCW positive); with fight_nm_per_rad > 0 it
    opposes the last command: −sign(cmd)·max(|torque_nm|, fight_nm_per_rad·|cmd|)."""

    torque_nm: float = 0.0
    fight_nm_per_rad: float = 0.0


@dataclass(frozen=True)
class EpsStateWindow(Window):
    state: int = ACTIVE


@dataclass(frozen=True)
class Slowed(Window):
    factor: float = 5.0  # the wheel moves at 1/factor of the model's speed


@dataclass(frozen=True)
class PoseJump(Window):
    left_m: float = 2.0


@dataclass(frozen=True)
class EpsScript:
    angle_noise_rad: float = 0.0               # σ of the reported road-wheel angle
    driver: tuple[Grab, ...] = ()
    states: tuple[EpsStateWindow, ...] = ()    # EPS_STATE other than ACTIVE
    engage_off: tuple[Window, ...] = ()        # ENGAGE = 0
    stuck: tuple[Window, ...] = ()
    slowed: tuple[Slowed, ...] = ()
    pose_jumps: tuple[PoseJump, ...] = ()
    seed: int = 7


class _FaultyActuator:
    """The plant's actuator with the script's stuck / slowed windows applied to its motion."""

    def __init__(self, inner, script: EpsScript) -> None:  # inner: actuator.ActuatorModel
        self.inner = inner
        self.script = script

    @property
    def delta_rad(self) -> float:
        return self.inner.delta_rad

    def command(self, t_s: float, angle_rad: float) -> None:
        self.inner.command(t_s, angle_rad)

    def step(self, t_s: float, dt_s: float) -> float:
        before = self.inner.delta_rad
        self.inner.step(t_s, dt_s)
        if any(w.holds(t_s) for w in self.script.stuck):
            self.inner.delta_rad = before
        else:
            for w in self.script.slowed:
                if w.holds(t_s):
                    self.inner.delta_rad = before + (self.inner.delta_rad - before) / w.factor
        return 0.5 * (before + self.inner.delta_rad)


class EpsPlant:
    """A Plant whose STEERING_STATUS / ADAS_REQUEST follow an EpsScript."""

    def __init__(self, plant: Plant, script: EpsScript) -> None:
        self.plant = plant
        self.script = script
        plant.act = _FaultyActuator(plant.act, script)  # type: ignore[assignment]
        self._rng = random.Random(script.seed)
        self._last_cmd_rad = plant.act.delta_rad
        self.driver_torque_nm = 0.0

    # Plant's interface, delegated
    @property
    def state(self):
        return self.plant.state

    @property
    def delta_rad(self) -> float:
        return self.plant.delta_rad

    @property
    def t_s(self) -> float:
        return self.plant.t_s

    def advance(self, dt_s: float) -> None:
        self.plant.advance(dt_s)

    def command(self, angle_rad: float) -> None:
        self._last_cmd_rad = angle_rad
        self.plant.command(angle_rad)

    def torque_nm(self, t: float) -> float:
        for g in self.script.driver:
            if g.holds(t):
                if g.fight_nm_per_rad > 0.0:
                    c = self._last_cmd_rad
                    mag = max(abs(g.torque_nm), g.fight_nm_per_rad * abs(c))
                    return -math.copysign(mag, c) if c != 0.0 else 0.0
                return g.torque_nm
        return 0.0

    def eps_state(self, t: float) -> int:
        for w in self.script.states:
            if w.holds(t):
                return w.state
        return ACTIVE

    def measure(self) -> Measurement:
        t = self.plant.t_s
        m = self.plant.measure()
        noise = self._rng.gauss(0.0, self.script.angle_noise_rad) \
            if self.script.angle_noise_rad > 0.0 else 0.0
        self.driver_torque_nm = self.torque_nm(t)
        for j in self.script.pose_jumps:
            if j.holds(t):
                phi = self.plant.state.phi_rad
                m = replace(m, x_m=m.x_m - math.sin(phi) * j.left_m,
                            y_m=m.y_m + math.cos(phi) * j.left_m)
        return replace(m, road_wheel_angle_rad=m.road_wheel_angle_rad + noise,
                       driver_torque_nm=self.driver_torque_nm, eps_state=self.eps_state(t),
                       engage=not any(w.holds(t) for w in self.script.engage_off))
