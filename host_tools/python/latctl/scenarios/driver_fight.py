"""The driver fights the command from 2 s to 3 s: a torque against the commanded angle
(100 N·m per rad, at least 2 N·m), as a driver holding the wheel straight. Override after
0.1 s, steering again 1.0 s after the fight ends."""
from ..emulator.eps import EpsScript, Grab
from .base import Criteria, Scenario, constant, fault_course
from .integration import SPEED_M_S

SCENARIO = Scenario(
    name="driver-fight",
    description="the driver fights the command (>= 2 N.m against it) from 2 s to 3 s",
    path=fault_course,
    speed=constant(SPEED_M_S),
    duration_s=6.0,
    eps=EpsScript(driver=(Grab(2.0, 3.0, torque_nm=2.0, fight_nm_per_rad=100.0),)),
    # a reaction test: the car runs unsteered while suspended (the EPS holds its angle)
    criteria=Criteria(max_abs_e_d_m=1.0, settle_max_abs_e_d_m=None),
    offline_ok=False,
)
