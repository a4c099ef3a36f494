"""S-curve: left then right bend (R = 40 m at the apexes, sine curvature) at 12 m/s."""
from .. import paths
from .base import TRACK_PROFILE, Criteria, Scenario, constant

SCENARIO = Scenario(
    name="s-curve",
    description="S-curve, R=40 m apexes, 60 m per bend, at 12 m/s (3.6 m/s2)",
    path=lambda: paths.s_curve(radius=40.0, arc_length=60.0, straight_length=60.0),
    speed=constant(12.0),
    duration_s=18.0,
    criteria=Criteria(max_abs_e_d_m=0.10),
    vehicle=TRACK_PROFILE,  # 3.60 m/s² at the apexes: just beyond ISO 11270's 3.5886
)
