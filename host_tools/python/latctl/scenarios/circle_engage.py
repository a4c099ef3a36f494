"""Engaging on the curve: circle R = 50 m at 15 m/s (4.5 m/s²) with no lead-in straight, the
car cornering on it (a driver steering) 0.5 m inside the path when latctl starts. After the
engage hold it must close the offset without a growing oscillation and then hold the circle."""
from .. import paths
from .base import Criteria, Scenario, constant, TRACK_PROFILE

SCENARIO = Scenario(
    name="circle-engage",
    description="engage on a R=50 m circle at 15 m/s, cornering 0.5 m off the path",
    path=lambda: paths.circle(50.0, turns=0.9),
    speed=constant(15.0),
    duration_s=15.0,
    start_offset_m=0.5,
    start_cornering=True,
    criteria=Criteria(max_abs_e_d_m=0.6, steady_from_s=8.0, steady_max_abs_e_d_m=0.02,
                      settle_max_abs_e_d_m=0.02),
    vehicle=TRACK_PROFILE,  # R = 50 m at 15 m/s is 4.5 m/s²
)
