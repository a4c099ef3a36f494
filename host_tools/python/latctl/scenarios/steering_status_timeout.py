"""STEERING_STATUS not sent for 0.1 s at 2 s: INTEGRATION_TIMEOUT once it is older than three
cycle times (the 4th missing cycle), ACTIVE again after the hold."""
from ..emulator.canio import Injection
from .base import RECOVER_S, Criteria, FaultWindow, Scenario, constant, fault_course
from .integration import INTEGRATION_TIMEOUT, SPEED_M_S

SCENARIO = Scenario(
    name="steering-status-timeout",
    description="STEERING_STATUS missing for 10 cycles at 2 s",
    path=fault_course,
    speed=constant(SPEED_M_S),
    duration_s=4.0,
    faults=(FaultWindow(2.0, 2.09, Injection(drop=frozenset({"STEERING_STATUS"})),
                        INTEGRATION_TIMEOUT, 3, RECOVER_S),),
    criteria=Criteria(max_abs_e_d_m=0.5, settle_max_abs_e_d_m=None,
                      allowed_faults=INTEGRATION_TIMEOUT),
    offline_ok=False,
)
