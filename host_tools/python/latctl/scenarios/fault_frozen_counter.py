"""Frozen counter: VEHICLE_SPEED repeats its COUNTER for 10 cycles. Repeats are discarded and
five errors in a row fault the stream (latctld's policy, can_counter.h), so COUNTER_ERROR (or
the speed timeout, three cycles without fresh speed) must show within 5 cycles."""
from ..emulator.canio import Injection
from .base import (COUNTER_ERROR, FAULT_SPEED_M_S, RECOVER_S, SPEED_TIMEOUT, Criteria,
                   FaultWindow, Scenario, constant, fault_course)

SCENARIO = Scenario(
    name="fault-frozen-counter",
    description="VEHICLE_SPEED COUNTER frozen for 10 cycles at 1.5 s",
    path=fault_course,
    speed=constant(FAULT_SPEED_M_S),
    duration_s=3.0,
    faults=(FaultWindow(1.5, 1.59, Injection(freeze_counter=frozenset({"VEHICLE_SPEED"})),
                        COUNTER_ERROR | SPEED_TIMEOUT, 5, RECOVER_S + 0.05),),
    criteria=Criteria(max_abs_e_d_m=0.2, settle_s=0.5,
                      allowed_faults=COUNTER_ERROR | SPEED_TIMEOUT),
    offline_ok=False,
)
