"""EPS_STATE = PERM_FAULT for 0.1 s at 2 s: ACTIVE = 0 in that cycle and never again until
latctld restarts (EPS_FAULT stays in FAULTS, INACTIVE_REASON EPS_PERM_FAULT)."""
from ..emulator.eps import PERM_FAULT, EpsScript, EpsStateWindow
from .base import Criteria, Scenario, constant, fault_course
from .integration import EPS_FAULT, SPEED_M_S

SCENARIO = Scenario(
    name="eps-perm-fault",
    description="EPS_STATE PERM_FAULT from 2.0 to 2.1 s: no engage afterwards",
    path=fault_course,
    speed=constant(SPEED_M_S),
    duration_s=3.5,
    eps=EpsScript(states=(EpsStateWindow(2.0, 2.1, state=PERM_FAULT),)),
    # the car runs on with the EPS holding its last angle: no tracking bound after 2 s
    criteria=Criteria(max_abs_e_d_m=None, settle_max_abs_e_d_m=None, allowed_faults=EPS_FAULT),
    offline_ok=False,
)
