"""Pose frames stop for 200 ms (both halves dropped). Real time only: in lock-step no sample
would close. POSE_TIMEOUT is due once the pose is older than 3 cycle times (the 4th missing
cycle); one more cycle is allowed for the real-time schedule's jitter."""
from ..emulator.canio import Injection
from .base import (ENGAGE_HOLD_CYCLES, FAULT_SPEED_M_S, POSE_TIMEOUT, Criteria, FaultWindow,
                   Scenario, constant, fault_course)

SCENARIO = Scenario(
    name="fault-pose-stop",
    description="POSE_XY and POSE_HEADING not sent for 200 ms at 3 s (real time)",
    path=fault_course,
    speed=constant(FAULT_SPEED_M_S),
    duration_s=5.5,
    faults=(FaultWindow(300, 319, Injection(drop=frozenset({"POSE_XY", "POSE_HEADING"})),
                        POSE_TIMEOUT, 5, ENGAGE_HOLD_CYCLES + 15),),
    criteria=Criteria(max_abs_e_d_m=0.3, allowed_faults=POSE_TIMEOUT),
    realtime_only=True,
    offline_ok=False,
)
