"""Bad checksums: YAW_RATE with a wrong CRC for 5 cycles, later POSE_HEADING for 3 (it still
closes the sample). Each bad frame is a CHECKSUM_ERROR in that very cycle."""
from ..emulator.canio import Injection
from .base import (CHECKSUM_ERROR, FAULT_SPEED_M_S, POSE_TIMEOUT, RECOVER_S, YAW_RATE_TIMEOUT,
                   Criteria, FaultWindow, Scenario, constant, fault_course)

SCENARIO = Scenario(
    name="fault-bad-checksum",
    description="YAW_RATE CRC wrong for 5 cycles at 1.5 s, POSE_HEADING for 3 cycles at 3 s",
    path=fault_course,
    speed=constant(FAULT_SPEED_M_S),
    duration_s=4.5,
    faults=(FaultWindow(1.5, 1.54, Injection(bad_checksum=frozenset({"YAW_RATE"})),
                        CHECKSUM_ERROR, 0, RECOVER_S),
            FaultWindow(3.0, 3.02, Injection(bad_checksum=frozenset({"POSE_HEADING"})),
                        CHECKSUM_ERROR, 0, RECOVER_S)),
    criteria=Criteria(max_abs_e_d_m=0.2, settle_s=0.5,
                      allowed_faults=CHECKSUM_ERROR | YAW_RATE_TIMEOUT | POSE_TIMEOUT),
    offline_ok=False,
)
