"""The driver grabs the wheel with 3 N·m for 0.5 s at 2 s: steering is suspended once the
torque has lasted driver_override_time (0.1 s), resumes driver_release_time (1.0 s) after it
is gone, through the bumpless engage."""
from ..emulator.eps import EpsScript, Grab
from .base import Criteria, Scenario, constant, fault_course
from .integration import SPEED_M_S

SCENARIO = Scenario(
    name="driver-override",
    description="a 3 N.m grab of the wheel for 0.5 s at 2 s",
    path=fault_course,
    speed=constant(SPEED_M_S),
    duration_s=5.5,
    eps=EpsScript(driver=(Grab(2.0, 2.5, torque_nm=3.0),)),
    # a reaction test: the car runs unsteered while suspended (the EPS holds its angle)
    criteria=Criteria(max_abs_e_d_m=1.0, settle_max_abs_e_d_m=None),
    offline_ok=False,
)
