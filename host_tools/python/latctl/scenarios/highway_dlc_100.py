"""Highway double lane change (3.5 m) at 100 km/h, transitions sized for 3 m/s²."""
from .. import paths
from .base import Criteria, Scenario, constant

V = 100.0 / 3.6

SCENARIO = Scenario(
    name="highway-dlc-100",
    description="highway double lane change, 3.5 m, 3 m/s2 peak, at 100 km/h",
    path=lambda: paths.highway_double_lane_change(speed=V, peak_accel=3.0, lane_length=80.0,
                                                  straight_length=60.0),
    speed=constant(V),
    duration_s=12.0,
    criteria=Criteria(max_abs_e_d_m=0.10),
)
