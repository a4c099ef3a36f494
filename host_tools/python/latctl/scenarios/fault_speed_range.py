"""Speed out of range: VX = 80 m/s (the DBC allows −10..70) for 10 cycles. The frame is
dropped with RANGE_ERROR in the same cycle; the emulator's true speed is unchanged."""
from ..emulator.canio import Injection
from .base import (FAULT_SPEED_M_S, RANGE_ERROR, RECOVER_S, SPEED_TIMEOUT, Criteria,
                   FaultWindow, Scenario, constant, fault_course)

SCENARIO = Scenario(
    name="fault-speed-range",
    description="VEHICLE_SPEED.VX = 80 m/s (out of its DBC range) for 10 cycles at 1.5 s",
    path=fault_course,
    speed=constant(FAULT_SPEED_M_S),
    duration_s=3.0,
    faults=(FaultWindow(1.5, 1.59, Injection(override={"VX": 80.0}),
                        RANGE_ERROR, 0, RECOVER_S),),
    criteria=Criteria(max_abs_e_d_m=0.2, settle_s=0.5,
                      allowed_faults=RANGE_ERROR | SPEED_TIMEOUT),
    offline_ok=False,
)
