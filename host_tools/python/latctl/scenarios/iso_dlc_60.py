"""ISO 3888-1 double lane change at 60 km/h: 3.5 m offset, 30 m transitions both ways (as the
issue specifies; the standard's 25 m return section would need 9.5 m/s² and 0.55 rad/s of
steering at this speed, beyond the 0.4 rad/s actuator), 25 m in the passing lane."""
from .. import paths
from .base import Criteria, Scenario, constant, TRACK_PROFILE

SCENARIO = Scenario(
    name="iso-dlc-60",
    description="ISO 3888-1 double lane change, 30 m transitions, at 60 km/h",
    path=lambda: paths.iso_double_lane_change(sections={"back": 30.0, "exit": 70.0}),
    speed=constant(60.0 / 3.6),
    duration_s=9.5,
    criteria=Criteria(max_abs_e_d_m=0.25),
    vehicle=TRACK_PROFILE,  # it peaks at 6.7 m/s² and 24 m/s³
)
