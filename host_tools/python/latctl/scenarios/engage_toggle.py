"""The driver switches lateral control off for 0.5 s at 2 s (ADAS_REQUEST.ENGAGE = 0) on the
fault course: ACTIVE = 0 in the very cycle ENGAGE is 0, ACTIVE = 1 again in the first cycle it
is 1 (no fault, so no hold), starting from the measured wheel angle (no step)."""
from ..emulator.eps import EpsScript, Window
from .base import Criteria, Scenario, constant, fault_course
from .integration import SPEED_M_S

SCENARIO = Scenario(
    name="engage-toggle",
    description="ENGAGE = 0 from 2.0 to 2.5 s on the fault course",
    path=fault_course,
    speed=constant(SPEED_M_S),
    duration_s=5.0,
    eps=EpsScript(engage_off=(Window(2.0, 2.5),)),
    # a reaction test: the car runs unsteered while suspended (the EPS holds its angle)
    criteria=Criteria(max_abs_e_d_m=1.0, settle_max_abs_e_d_m=None),
    offline_ok=False,
)
