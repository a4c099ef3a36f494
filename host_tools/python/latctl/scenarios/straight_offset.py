"""Straight road, starting 1 m left of it with 5° heading error: the pure regulator."""
import math

from .. import paths
from .base import Criteria, Scenario, constant, TRACK_PROFILE

SCENARIO = Scenario(
    name="straight-offset",
    description="straight at 15 m/s from 1 m lateral offset and 5 deg heading error",
    path=lambda: paths.straight(400.0),
    speed=constant(15.0),
    duration_s=14.0,
    start_offset_m=1.0,
    start_heading_rad=math.radians(5.0),
    # max: 2.32 m since the 1 s engage blend (the heading error is fed back gradually too)
    criteria=Criteria(max_abs_e_d_m=2.4, from_s=0.0, steady_from_s=8.0,
                      steady_max_abs_e_d_m=0.02),
    vehicle=TRACK_PROFILE,  # 1.65 m off when the hold ends: beyond sedan.toml's 1.0 m engage bound
)
