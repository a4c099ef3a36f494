"""A localisation glitch at 30 m/s: from 3 s on the reported pose is 2 m left of the car (which
itself has not moved). The controller steers to close a 2 m error; the safety envelope keeps
every STEERING_CMD within max_lat_accel and max_lat_jerk of the bicycle model (ISO 11270:
3.59 m/s², 5 m/s³, on the steps that raise the measured lateral acceleration), so the car moves
over gently instead of swerving. The figures are against the true path, so the car ends about
2 m right of it, as the glitch asks. (With the shipped weights the controller asks for more
jerk than ISO allows; the envelope clamps it, and lets the steps back go at the EPS's rate.)"""
from .. import paths
from ..emulator.eps import EpsScript, PoseJump
from .base import Criteria, Scenario, constant

SCENARIO = Scenario(
    name="pose-jump-30",
    description="straight at 30 m/s, the reported pose jumps 2 m left at 3 s",
    path=lambda: paths.straight(400.0),
    speed=constant(30.0),
    duration_s=9.0,
    eps=EpsScript(pose_jumps=(PoseJump(3.0, 1e9, left_m=2.0),)),
    criteria=Criteria(max_abs_e_d_m=3.0, settle_max_abs_e_d_m=None),
)
