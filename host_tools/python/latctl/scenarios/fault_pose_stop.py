"""Pose frames stop for 200 ms (both halves dropped). Real time only: in lock-step no sample
would close. POSE_TIMEOUT is due once the pose is older than 3 cycle times (the 4th missing
cycle); one more cycle is allowed for the real-time schedule's jitter. It runs at 20 Hz, which
the TCG VM sustains (the 200 ms gap is still 4 cycles, more than the 3-cycle timeout).
It lasts 4.5 s like fault-bad-checksum: re-engaging takes up to RECOVER_S after the gap, and the
settle window (the last 0.5 s) must begin well after the car is back under control, so that it
measures the settled error and not how fast a slow (instrumented, loaded) run converged: at 3.5 s
the window began ~0.7 s after re-engaging, and a fresh-clone CI run missed 0.05 m by 1 mm."""
from ..emulator.canio import Injection
from .base import (FAULT_SPEED_M_S, POSE_TIMEOUT, RECOVER_S, Criteria, FaultWindow, Scenario,
                   constant, fault_course)

SCENARIO = Scenario(
    name="fault-pose-stop",
    description="POSE_XY and POSE_HEADING not sent for 200 ms at 1.5 s (real time)",
    path=fault_course,
    speed=constant(FAULT_SPEED_M_S),
    duration_s=4.5,
    faults=(FaultWindow(1.5, 1.699, Injection(drop=frozenset({"POSE_XY", "POSE_HEADING"})),
                        POSE_TIMEOUT, 3 + 1 + 1, RECOVER_S + 0.1),),
    criteria=Criteria(max_abs_e_d_m=0.3, settle_s=0.5, allowed_faults=POSE_TIMEOUT),
    realtime_only=True,
    realtime_hz=20.0,
    offline_ok=False,
)
