"""Stale trajectory: the planner stops republishing at 3 s. The last publish was at 2.8 s, so
TRAJ_STALE is due 1 s later; until then latctld keeps steering on it. Republishing at 5 s
clears it."""
from .base import (ENGAGE_HOLD_CYCLES, FAULT_SPEED_M_S, TRAJ_STALE, TRAJ_STALE_CYCLES,
                   Criteria, FaultWindow, RunContext, Scenario, constant, fault_course)
from ..emulator.canio import Injection

STOP, RESUME, LAST_PUBLISH = 300, 500, 280


def event(ctx: RunContext, k: int) -> None:
    if k == STOP:
        ctx.stop_heartbeat()
    elif k == RESUME:
        ctx.publish()
        ctx.resume_heartbeat()


SCENARIO = Scenario(
    name="fault-traj-stale",
    description="trajectory not republished from 3 s to 5 s (stale after 1 s)",
    path=fault_course,
    speed=constant(FAULT_SPEED_M_S),
    duration_s=7.0,
    event=event,
    faults=(FaultWindow(STOP, RESUME, Injection(), TRAJ_STALE,
                        LAST_PUBLISH + TRAJ_STALE_CYCLES - STOP + 2, ENGAGE_HOLD_CYCLES + 5,
                        active_until_detect=True),),
    criteria=Criteria(max_abs_e_d_m=0.3, allowed_faults=TRAJ_STALE),
    offline_ok=False,
)
