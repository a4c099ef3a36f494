"""A single 3.5 m lane change at 100 km/h that stays inside ISO 11270 — peak 1.5 m/s² and a
path jerk of 2.5 m/s³ — with the default (street) profile tables/sedan.toml: the safety envelope
must not bite on driving within it (no clamp), and the lane change is tracked as closely as on
the track profile."""
from .. import paths
from ..paths import _lateral_path
from .base import Criteria, Scenario, constant

V_M_S = 100.0 / 3.6
PEAK_M_S2 = 1.5   # path jerk a^1.5·sqrt(2π/h) = 2.46 m/s³ at h = 3.5 m


def _path() -> paths.Path2D:
    length = paths.transition_length_for(3.5, V_M_S, PEAK_M_S2)
    return _lateral_path([(60.0, 0.0), (length, 3.5), (150.0, 0.0)], 0.5)


SCENARIO = Scenario(
    name="highway-lc-iso-100",
    description="single 3.5 m lane change at 100 km/h inside ISO 11270 (1.5 m/s2, 2.5 m/s3), "
                "street profile",
    path=_path,
    speed=constant(V_M_S),
    duration_s=11.0,
    criteria=Criteria(max_abs_e_d_m=0.03),
)
