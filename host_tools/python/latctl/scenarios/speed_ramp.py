"""Speed ramp 0 → 30 m/s at 1 m/s² over a long S-bend: engages when the speed crosses the
engage speed, then sweeps the whole gain table while steering."""
from .. import paths
from .base import Criteria, Scenario, join, ramp

SCENARIO = Scenario(
    name="speed-ramp",
    description="0 to 30 m/s at 1 m/s2 (crosses the 0.3 m/s engage speed at 1.3 s) over an R=300 m S-bend",
    path=lambda: join(paths.straight(60.0),
                      paths.s_curve(radius=300.0, arc_length=150.0, straight_length=60.0),
                      paths.straight(200.0)),
    speed=ramp(0.0, 30.0, 1.0, 31.0),
    duration_s=30.0,
    start_offset_m=0.3,
    criteria=Criteria(max_abs_e_d_m=0.35, from_s=0.0, steady_from_s=8.0,
                      steady_max_abs_e_d_m=0.10),
)
