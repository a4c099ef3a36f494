"""Trajectory writer killed in the middle of a write: at 3 s a writer process makes the
seqlock odd, scribbles NaN over half the points and is SIGKILLed. latctld must never use the
torn content: it keeps steering on the last good trajectory until that goes stale (TRAJ_STALE
1 s after the last good publish), then stops; a restarted planner's publish at 5 s recovers."""
from ..emulator.canio import Injection
from .base import (ENGAGE_HOLD_CYCLES, FAULT_SPEED_M_S, TRAJ_INVALID, TRAJ_STALE,
                   TRAJ_STALE_CYCLES, Criteria, FaultWindow, RunContext, Scenario, constant,
                   fault_course)

KILL, RESTART, LAST_PUBLISH = 300, 500, 280


def event(ctx: RunContext, k: int) -> None:
    if k == KILL:
        ctx.stop_heartbeat()
        ctx.kill_writer_mid_write()
    elif k == RESTART:
        ctx.publish()
        ctx.resume_heartbeat()


SCENARIO = Scenario(
    name="fault-traj-killed",
    description="trajectory writer SIGKILLed mid-write at 3 s, planner restarted at 5 s",
    path=fault_course,
    speed=constant(FAULT_SPEED_M_S),
    duration_s=7.0,
    event=event,
    faults=(FaultWindow(KILL, RESTART, Injection(), TRAJ_STALE,
                        LAST_PUBLISH + TRAJ_STALE_CYCLES - KILL + 2, ENGAGE_HOLD_CYCLES + 5,
                        active_until_detect=True),),
    criteria=Criteria(max_abs_e_d_m=0.3, allowed_faults=TRAJ_STALE | TRAJ_INVALID),
    offline_ok=False,
)
