"""Trajectory writer killed in the middle of a write: at 1.5 s a writer process makes the
seqlock odd, scribbles NaN over half the points and is SIGKILLed. latctld must never use the
torn content: it keeps steering on the last good trajectory until that goes stale, then stops;
a restarted planner's publish at 3 s recovers (base.trajectory_outage)."""
from .base import trajectory_outage

SCENARIO = trajectory_outage("fault-traj-killed",
                             "trajectory writer SIGKILLed mid-write at 1.5 s, planner back at 3 s",
                             kill_writer=True)
