"""EPS_STATE = TEMP_FAULT for 0.3 s at 2 s: EPS_FAULT and ACTIVE = 0 in that cycle, ACTIVE
again after the 0.5 s engage hold once the EPS is back."""
from ..emulator.canio import Injection
from ..emulator.eps import TEMP_FAULT, EpsScript, EpsStateWindow
from .base import RECOVER_S, Criteria, FaultWindow, Scenario, constant, fault_course
from .integration import EPS_FAULT, SPEED_M_S

SCENARIO = Scenario(
    name="eps-temp-fault",
    description="EPS_STATE TEMP_FAULT from 2.0 to 2.3 s",
    path=fault_course,
    speed=constant(SPEED_M_S),
    duration_s=4.5,
    eps=EpsScript(states=(EpsStateWindow(2.0, 2.3, state=TEMP_FAULT),)),
    faults=(FaultWindow(2.0, 2.29, Injection(), EPS_FAULT, 0, RECOVER_S),),
    criteria=Criteria(max_abs_e_d_m=1.0, settle_max_abs_e_d_m=None, allowed_faults=EPS_FAULT),
    offline_ok=False,
)
