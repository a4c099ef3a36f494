"""The regulator at highway speed: a straight at 30 m/s from 0.8 m lateral offset (inside the
1 m engage bound; no heading error, so the offset does not grow during the engage hold)."""
from .. import paths
from .base import Criteria, Scenario, constant, TRACK_PROFILE

SCENARIO = Scenario(
    name="straight-offset-30",
    description="straight at 30 m/s from 0.8 m lateral offset",
    path=lambda: paths.straight(500.0),
    speed=constant(30.0),
    duration_s=14.0,
    start_offset_m=0.8,
    criteria=Criteria(max_abs_e_d_m=0.85, steady_from_s=8.0, steady_max_abs_e_d_m=0.02),
    vehicle=TRACK_PROFILE,  # closing 0.8 m at 30 m/s, the shipped weights want more than 5 m/s³
)
