"""What the vehicle-integration scenarios share (issue 12: ENGAGE, the driver, the EPS, the
actuator monitor, the two integration timeouts, the safety envelope). Not a scenario itself.

Their reactions, as latctld documents them (platform/linux/daemon/README.md, "Engage, override and
the EPS") and tests/hil/test_integration.py checks cycle by cycle from the cantools-decoded
frames: ENGAGE 0 → ACTIVE = 0 in that cycle; driver torque above 1.5 N·m for 0.1 s →
suspended, back 1.0 s after the torque is gone, without a step; EPS TEMP_FAULT → EPS_FAULT in
that cycle, ACTIVE again after the 0.5 s hold once clear; PERM_FAULT → never again; a stuck or
slowed wheel → ACTUATOR_MISMATCH 0.3 s after the mismatch exceeds 0.05 rad, latched until
ENGAGE is switched off; STEERING_STATUS or ADAS_REQUEST missing → INTEGRATION_TIMEOUT at the
fourth missing cycle.
"""
from __future__ import annotations

from .. import paths
from .base import clothoid, join

SPEED_M_S = 15.0           # the fault course's speed (base.fault_course)
EPS_FAULT = 1 << 14        # FAULTS bits (dbc/latctl.dbc)
INTEGRATION_TIMEOUT = 1 << 15
# LATCTL_ENGAGE_STATUS.INACTIVE_REASON (dbc/latctl.dbc VAL_ table)
REASONS = {"NONE": 0, "INIT": 1, "EPS_PERM_FAULT": 2, "EPS_TEMP_FAULT": 3,
           "ACTUATOR_MISMATCH": 4, "FAULT": 5, "NOT_ENGAGED": 6, "EPS_NOT_READY": 7,
           "DRIVER_OVERRIDE": 8, "DRIVER_RELEASE": 9, "ENGAGE_HOLD": 10,
           "BELOW_ENGAGE_SPEED": 11, "ERROR_TOO_LARGE": 12}
# tables/sedan.toml's (issue 12 defaults)
OVERRIDE_S, RELEASE_S, MISMATCH_S, HOLD_S = 0.1, 1.0, 0.3, 0.5

ACTUATOR_SPEED_M_S = 10.0


def actuator_course() -> paths.Path2D:
    """For the actuator faults: 10 m straight, a 10 m clothoid (2.5 m/s³ at 10 m/s), then a
    quarter of a 40 m circle (2.5 m/s², about 0.08 rad of steering: a wheel that does not follow
    is soon 0.05 rad off)."""
    return join(paths.straight(10.0), clothoid(10.0, 1.0 / 40.0), paths.circle(40.0, turns=0.25))
