"""Bad checksums: YAW_RATE with a wrong CRC for 5 cycles, later POSE_HEADING for 3 (it still
closes the sample). Each bad frame is a CHECKSUM_ERROR in that very cycle."""
from ..emulator.canio import Injection
from .base import (CHECKSUM_ERROR, ENGAGE_HOLD_CYCLES, FAULT_SPEED_M_S, POSE_TIMEOUT,
                   YAW_RATE_TIMEOUT, Criteria, FaultWindow, Scenario, constant, fault_course)

SCENARIO = Scenario(
    name="fault-bad-checksum",
    description="YAW_RATE CRC wrong for 5 cycles at 3 s, POSE_HEADING for 3 cycles at 6 s",
    path=fault_course,
    speed=constant(FAULT_SPEED_M_S),
    duration_s=9.0,
    faults=(FaultWindow(300, 304, Injection(bad_checksum=frozenset({"YAW_RATE"})),
                        CHECKSUM_ERROR, 0, ENGAGE_HOLD_CYCLES + 5),
            FaultWindow(600, 602, Injection(bad_checksum=frozenset({"POSE_HEADING"})),
                        CHECKSUM_ERROR, 0, ENGAGE_HOLD_CYCLES + 5)),
    criteria=Criteria(max_abs_e_d_m=0.2,
                      allowed_faults=CHECKSUM_ERROR | YAW_RATE_TIMEOUT | POSE_TIMEOUT),
    offline_ok=False,
)
