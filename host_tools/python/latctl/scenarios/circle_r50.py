"""Circle R = 50 m at 15 m/s (4.5 m/s²), entered from a straight: steady-state cornering,
where the feedforward must cancel the lateral error."""
from .. import paths
from .base import Criteria, Scenario, constant, join, TRACK_PROFILE

SCENARIO = Scenario(
    name="circle-r50",
    description="circle R=50 m at 15 m/s after a 30 m straight; steady state from 10 s",
    path=lambda: join(paths.straight(30.0), paths.circle(50.0, turns=0.9)),
    speed=constant(15.0),
    duration_s=18.0,
    criteria=Criteria(max_abs_e_d_m=0.3, steady_from_s=10.0, steady_max_abs_e_d_m=0.01,
                      settle_max_abs_e_d_m=0.01),
    vehicle=TRACK_PROFILE,  # R = 50 m at 15 m/s is 4.5 m/s²
)
