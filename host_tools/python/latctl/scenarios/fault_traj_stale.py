"""Stale trajectory: the planner stops republishing at 1.5 s and is back at 3 s (see
base.trajectory_outage for the expected reaction)."""
from .base import trajectory_outage

SCENARIO = trajectory_outage("fault-traj-stale",
                             "trajectory not republished from 1.5 s to 3 s (stale after 1 s)",
                             kill_writer=False)
