"""Creeping at 0.5 m/s (just above the engage speed) from a 0.2 m, 3° offset: the low-speed
end of the table, where the dynamic model is nearly singular."""
import math

from .. import paths
from .base import Criteria, Scenario, constant

SCENARIO = Scenario(
    name="creep",
    description="straight at 0.5 m/s from 0.2 m offset and 3 deg heading error",
    path=lambda: paths.straight(40.0, ds=0.1),
    speed=constant(0.5),
    duration_s=30.0,
    start_offset_m=0.2,
    start_heading_rad=math.radians(3.0),
    criteria=Criteria(max_abs_e_d_m=0.25, steady_from_s=25.0, steady_max_abs_e_d_m=0.1,
                      settle_max_abs_e_d_m=0.1),
)
