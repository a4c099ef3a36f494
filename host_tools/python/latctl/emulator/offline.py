"""An in-process stand-in for latctld: the float64 reference controller (latctl.reference)
behind the same CAN quantisation, for fast offline runs and tuning without a bus.

It is not a second daemon: it has no fault handling, only latctld's engagement rule (inputs
good for `hold_s`, then ACTIVE while vx ≥ engage speed) and its bumpless engage: while not
ACTIVE the controller is held (reference.hold) at the measured road-wheel angle when the EPS
reports one (STEERING_STATUS), else at the angle last commanded; from the first ACTIVE cycle
the error feedback is blended in, α = 0 on that cycle and then rising linearly to 1 over the
vehicle file's engage_blend_time; the measured angle feeds the actuator estimate every cycle.
Signals pass through the DBC codec (pack with counter and CRC, unpack), so the controller sees
exactly the resolution latctld sees.

Gains: a table (latctl.table_file.Table, the interpolated rows latctld itself uses) when one is
given; otherwise the exact gains of latctl.lqr for the vehicle file's method (CARE, DARE or the
actuator-augmented DARE) and its weight schedule at the received speed.
"""
from __future__ import annotations

from functools import lru_cache
from typing import Callable

import numpy as np

from .. import lqr, reference
from ..vehicle import VehicleFile
from .canio import INPUTS, ROAD_WHEEL_ANGLE_MAX_RAD, FrameCodec, Injection
from .drive import Answer
from .sensors import Measurement


class ReferenceController:
    def __init__(self, vf: VehicleFile, map_points: np.ndarray, dt_s: float = 0.01,
                 hold_s: float = 0.5, codec: FrameCodec | None = None,
                 table=None) -> None:
        self.vf = vf
        self.traj = reference.Trajectory.from_map(map_points)
        self.dt_s = dt_s
        self.hold_cycles = int(round(hold_s / dt_s))
        self.codec = codec or FrameCodec()
        self.ctx = reference.Context()
        self.cycles = 0
        self.active_cycles = 0
        self.blend_s = vf.engage_blend_time
        self.delta_ff: list[float] = []  # per cycle, like latctld's --trace column
        self._gain: Callable[[float], np.ndarray]
        if table is not None:
            self._gain = table.gain_at
        else:
            @lru_cache(maxsize=4096)
            def exact_gain(vx_cm_s: int) -> tuple[float, ...]:
                v = max(vx_cm_s / 100.0, vf.v_min)
                q, r = vf.weights_at(v)
                return tuple(lqr.gain(vf.chassis, q, r, v, vf.method, vf.ts,
                                      vf.actuator_delay, vf.actuator_lag))

            # VX arrives in 0.01 m/s steps, so caching on the raw value loses nothing
            self._gain = lambda vx: np.array(exact_gain(int(round(vx * 100.0))))

    def _through_can(self, m: Measurement) -> dict[str, float]:
        values = {"VX": m.vx_m_s, "VY": m.vy_m_s, "YAW_RATE": m.yaw_rate_rad_s,
                  "X": m.x_m, "Y": m.y_m, "HEADING": m.heading_rad}
        angle = min(max(m.road_wheel_angle_rad, -ROAD_WHEEL_ANGLE_MAX_RAD),
                    ROAD_WHEEL_ANGLE_MAX_RAD)  # as VehicleBus.send_sample: the DBC's range
        values.update({"ROAD_WHEEL_ANGLE": angle, "DRIVER_TORQUE": m.driver_torque_nm,
                       "EPS_STATE": m.eps_state, "ENGAGE": int(m.engage)})
        out: dict[str, float] = {}
        for name in INPUTS:
            sig = {k: values[k] for k in self.codec.by_name[name].signal_tree if k in values}
            decoded = self.codec.unpack(self.codec.pack(name, sig, 0))
            assert decoded is not None
            out.update({k: v for k, v in decoded[1].items() if k in values})
        return out

    def exchange(self, meas: Measurement, inj: Injection, t_s: float) -> Answer:
        s = self._through_can(meas)
        st = reference.quantise_state(s["X"], s["Y"], s["HEADING"], s["VX"], s["VY"],
                                      s["YAW_RATE"])
        measured = s.get("ROAD_WHEEL_ANGLE")
        self.cycles += 1
        holding = self.cycles <= self.hold_cycles
        if holding:
            # latctld before its first ACTIVE: the wheel where the EPS says it is (else where
            # it was last sent), no error feedback
            reference.hold(self.ctx, self.ctx.last_delta if measured is None else measured)
            self.ctx.blend = 0.0
        else:
            self.ctx.blend = (1.0 if self.blend_s <= 0.0 else
                              min(self.active_cycles * self.dt_s / self.blend_s, 1.0))
            self.active_cycles += 1
        self.ctx.measured = measured
        res = reference.cycle(self.ctx, self.vf, self._gain, self.traj, st, self.dt_s)
        self.delta_ff.append(res.delta_ff)
        engaged = not holding and not res.flags & reference.HOLD_FLAGS
        steer = self.ctx.hist[1] if holding else res.delta  # held: the angle it was held at
        return Answer(steer_rad=steer, active=engaged, state=2 if engaged else 1,
                      lat_error_m=float(res.e[0]), heading_error_rad=float(res.e[2]))
