"""The wheel sticks from 0.6 s to 1.8 s (the clothoid into the 40 m circle begins at 1 s): the
commanded angle leaves the measured one, ACTUATOR_MISMATCH 0.3 s after the monitor's residual
exceeds 0.05 rad; latched until the driver switches ENGAGE off (2.2 to 2.3 s); then the engage hold and the
bumpless engage, about 0.6 m off the circle (engaging is refused beyond 1.0 m)."""
from ..emulator.eps import EpsScript, Window
from .base import Criteria, Scenario, constant
from .integration import ACTUATOR_SPEED_M_S, EPS_FAULT, actuator_course

SCENARIO = Scenario(
    name="actuator-stuck",
    description="road wheel stuck 0.6..1.8 s entering a 40 m circle; ENGAGE off 2.2..2.3 s",
    path=actuator_course,
    speed=constant(ACTUATOR_SPEED_M_S),
    duration_s=6.0,
    eps=EpsScript(stuck=(Window(0.6, 1.8),), engage_off=(Window(2.2, 2.3),)),
    # the car leaves the circle while the wheel fails: no tracking bound
    criteria=Criteria(max_abs_e_d_m=None, settle_max_abs_e_d_m=None, allowed_faults=EPS_FAULT),
    offline_ok=False,
)
