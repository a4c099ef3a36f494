"""The wheel moves at a twentieth of its speed from 0.6 s to 1.8 s (a failing EPS motor)
entering the 40 m circle: ACTUATOR_MISMATCH as for the stuck wheel, latched until ENGAGE is
switched off (2.2 to 2.3 s), then engaging again after the hold."""
from ..emulator.eps import EpsScript, Slowed, Window
from .base import Criteria, Scenario, constant
from .integration import ACTUATOR_SPEED_M_S, EPS_FAULT, actuator_course

SCENARIO = Scenario(
    name="actuator-slowed",
    description="road wheel 20x slower 0.6..1.8 s entering a 40 m circle; ENGAGE off 2.2..2.3 s",
    path=actuator_course,
    speed=constant(ACTUATOR_SPEED_M_S),
    duration_s=6.0,
    eps=EpsScript(slowed=(Slowed(0.6, 1.8, factor=20.0),), engage_off=(Window(2.2, 2.3),)),
    # the car leaves the circle while the wheel fails: no tracking bound
    criteria=Criteria(max_abs_e_d_m=None, settle_max_abs_e_d_m=None, allowed_faults=EPS_FAULT),
    offline_ok=False,
)
