"""Vehicle integration end to end on vcan (results: conftest.hil_results; issue 12): each
reaction of latctld to ENGAGE, the driver, the EPS and the actuator, from the frames latctld put
on the bus as cantools decodes them (the emulator's per-cycle record, NAME.csv), and for the pose
jump at 30 m/s every STEERING_CMD of the run's CAN log (NAME.can.log) decoded here with cantools
and checked against the ISO 11270 envelope of the vehicle file's bicycle model.

The numbers are restated from the documentation (platform/linux/daemon/README.md, "Engage, override
and the EPS"; tables/sedan.toml's issue-12 figures), so loosening a scenario cannot pass them.
Every run must also pass its own criteria and latctl/scenarios/faultcheck.py (never ACTIVE with
a fault bit, no STEERING_CMD step beyond the rate limit, STEER_ANGLE while ACTIVE = 0 held or
the measured angle).
"""
from __future__ import annotations

import csv
import math
import tomllib

import cantools
import numpy as np
import pytest

from conftest import INTEGRATION, REPO, load_result

DT_S = 0.01
STEP_RAD = 0.4 * DT_S + 1.5e-4   # max_steer_rate per cycle plus rounding: "no step"
OVERRIDE_S, RELEASE_S, HOLD_S, MISMATCH_S = 0.1, 1.0, 0.5, 0.3
EPS_FAULT, INTEGRATION_TIMEOUT = 1 << 14, 1 << 15
R = {"NONE": 0, "INIT": 1, "EPS_PERM_FAULT": 2, "EPS_TEMP_FAULT": 3, "ACTUATOR_MISMATCH": 4,
     "FAULT": 5, "NOT_ENGAGED": 6, "EPS_NOT_READY": 7, "DRIVER_OVERRIDE": 8,
     "DRIVER_RELEASE": 9, "ENGAGE_HOLD": 10, "BELOW_ENGAGE_SPEED": 11, "ERROR_TOO_LARGE": 12}


def rows(out, name: str) -> dict[str, np.ndarray]:
    with (out / f"{name}.csv").open(newline="") as f:
        data = list(csv.reader(f))
    head, body = data[0], np.array([[float(v) for v in r] for r in data[1:]])
    return {h: body[:, i] for i, h in enumerate(head)}


def at(rec, t_s: float) -> int:
    """The first cycle at or after t_s."""
    return int(np.searchsorted(rec["t"], t_s - 1e-9))


def no_step(rec, i: int) -> None:
    """The first active command after a pause starts from the angle the frame before held."""
    assert abs(rec["delta_cmd"][i] - rec["delta_cmd"][i - 1]) <= STEP_RAD, i


@pytest.fixture(scope="module")
def results(hil_results):
    for name in INTEGRATION:
        doc = load_result(hil_results, name)
        assert doc["passed"], f"{name}: " + "; ".join(doc["failures"])
        assert doc["figures"]["bad_frames"] == 0
        assert doc["notes"]["latctld_exit"] == 0
    return hil_results


def test_engage_off_is_inactive_in_that_cycle_and_resumes_without_a_step(results):
    rec = rows(results, "engage-toggle")
    on, off = at(rec, 2.0), at(rec, 2.5)
    assert rec["active"][on - 1] == 1
    assert (rec["active"][on:off] == 0).all()
    assert (rec["reason"][on:off] == R["NOT_ENGAGED"]).all()
    assert rec["active"][off] == 1      # no fault: no hold
    no_step(rec, off)


@pytest.mark.parametrize("name,release_at_s", [("driver-override", 2.5), ("driver-fight", 3.0)])
def test_override_suspends_within_a_cycle_of_its_time_and_resumes_after_release(
        results, name, release_at_s):
    rec = rows(results, name)
    high = np.flatnonzero(np.abs(rec["torque"]) > 1.5)
    first = int(high[0])
    assert rec["active"][first] == 1
    stop = first + int(np.argmax(rec["active"][first:] == 0))
    assert abs((stop - first) * DT_S - OVERRIDE_S) <= DT_S + 1e-9, (first, stop)
    assert rec["reason"][stop] == R["DRIVER_OVERRIDE"]
    release = at(rec, release_at_s)
    assert (rec["active"][stop:release] == 0).all()
    back = release + int(np.argmax(rec["active"][release:] == 1))
    assert abs((back - release) * DT_S - RELEASE_S) <= DT_S + 1e-9, (release, back)
    assert (rec["reason"][release:back] == R["DRIVER_RELEASE"]).all()
    no_step(rec, back)


def test_eps_temp_fault_disengages_in_that_cycle_and_engages_after_the_hold(results):
    rec = rows(results, "eps-temp-fault")
    i0, i1 = at(rec, 2.0), at(rec, 2.3)
    assert rec["active"][i0 - 1] == 1
    assert (rec["active"][i0:i1] == 0).all()
    assert ((rec["faults"][i0:i1].astype(int) & EPS_FAULT) != 0).all()
    assert (rec["reason"][i0:i1] == R["EPS_TEMP_FAULT"]).all()
    back = i1 + int(np.argmax(rec["active"][i1:] == 1))
    assert abs((back - i1) * DT_S - HOLD_S) <= DT_S + 1e-9
    no_step(rec, back)


def test_eps_perm_fault_never_engages_again(results):
    rec = rows(results, "eps-perm-fault")
    i0 = at(rec, 2.0)
    assert rec["active"][i0 - 1] == 1
    assert (rec["active"][i0:] == 0).all()
    assert ((rec["faults"][i0:].astype(int) & EPS_FAULT) != 0).all()
    assert (rec["reason"][i0:] == R["EPS_PERM_FAULT"]).all()
    assert len(rec["t"]) - i0 >= 100  # it was given a second to change its mind


@pytest.mark.parametrize("name", ["actuator-stuck", "actuator-slowed"])
def test_actuator_mismatch_latches_until_engage_is_switched_off(results, name):
    rec = rows(results, name)
    start, off, on = at(rec, 0.6), at(rec, 2.2), at(rec, 2.3)
    mismatch = np.flatnonzero(rec["reason"] == R["ACTUATOR_MISMATCH"])
    assert len(mismatch), "no ACTUATOR_MISMATCH"
    det = int(mismatch[0])
    print(f"{name}: ACTUATOR_MISMATCH {((det - start) * DT_S):.2f} s after the fault began")
    assert MISMATCH_S <= (det - start) * DT_S <= 1.5  # the wheel is only asked to move at 1 s
    assert (rec["active"][start:det] == 1).all()      # steering until it is detected
    assert (rec["active"][det:on] == 0).all()
    assert (rec["reason"][det:off] == R["ACTUATOR_MISMATCH"]).all()  # latched
    assert (rec["reason"][off:on] == R["NOT_ENGAGED"]).all()
    back = on + int(np.argmax(rec["active"][on:] == 1))
    assert rec["active"][back] == 1 and (back - off) * DT_S <= HOLD_S + 2 * DT_S + 1e-9
    no_step(rec, back)


@pytest.mark.parametrize("name", ["steering-status-timeout", "adas-request-timeout"])
def test_integration_timeouts(results, name):
    doc = load_result(results, name)
    assert doc["notes"]["detect_cycles@2s"] == 3   # the 4th missing cycle
    rec = rows(results, name)
    i = at(rec, 2.0) + 3
    assert rec["active"][i] == 0 and int(rec["faults"][i]) & INTEGRATION_TIMEOUT
    assert rec["reason"][i] == R["FAULT"]


# --------------------------------------------------------------------------- the envelope

def envelope_figures() -> dict[str, float]:
    """tables/sedan.toml's bicycle model and limits (issue-12 defaults where not given)."""
    doc = tomllib.loads((REPO / "tables" / "sedan.toml").read_text())
    a, b, cf, cr, m = (float(doc[k]) for k in ("a", "b", "cf", "cr", "m"))
    L = a + b
    return {"L": L, "K": m / L * (b / -cf - a / -cr),
            "max_lat_accel": float(doc.get("max_lat_accel", 3.0 + 9.81 * 0.06)),
            "max_lat_jerk": float(doc.get("max_lat_jerk", 5.0))}


def can_log(path):
    """(time, id, data) of every frame in a candump -L log."""
    for line in path.read_text().splitlines():
        stamp, _iface, frame = line.split()
        fid, data = frame.split("#")
        yield float(stamp.strip("()")), int(fid, 16), bytes.fromhex(data)


class EnvelopeCheck:
    """ISO 11270 on a stream of ACTIVE commands, in this test's own words (safety_envelope.h):
    the steady-state a_y = v²·δ/(L + K·v²) within max_lat_accel, but for counter-steer (δ against
    the measured v·r) while |v·r| is over it; a step that does not lower the measured |v·r|
    within max_lat_jerk·cycle. The sedan understeers, so the steady state is always valid."""

    def __init__(self, e: dict[str, float]):
        self.e, self.prev, self.n_active, self.worst_a, self.worst_j = e, None, 0, 0.0, 0.0

    def command(self, vx: float | None, yaw_rate: float, delta: float, active: bool) -> None:
        e = self.e
        if active and vx is not None and vx > 1.0:
            self.n_active += 1
            g = (e["L"] + e["K"] * vx * vx) / (vx * vx)
            ay_meas = vx * yaw_rate
            ay = abs(delta) / g
            if not (abs(ay_meas) > e["max_lat_accel"] and delta * ay_meas < 0.0):
                self.worst_a = max(self.worst_a, ay)
                assert ay <= e["max_lat_accel"] * (1 + 1e-6) + 1e-5, (vx, yaw_rate, delta, ay)
            if self.prev is not None and (delta - self.prev) * ay_meas >= 0.0:
                jerk = abs(delta - self.prev) / g / DT_S
                self.worst_j = max(self.worst_j, jerk)
                assert jerk <= e["max_lat_jerk"] * (1 + 1e-6) + 1e-3, (vx, yaw_rate, delta,
                                                                        self.prev)
        self.prev = delta


def test_pose_jump_at_30_m_s_stays_inside_the_envelope(results):
    """Every ACTIVE STEERING_CMD on the bus, decoded by cantools, against the steady-state
    lateral acceleration v²·δ/(L + K·v²) at the latest VEHICLE_SPEED, and its change from the
    previous STEERING_CMD against max_lat_jerk·cycle where it does not lower the latest
    YAW_RATE's v·r (EnvelopeCheck)."""
    db = cantools.database.load_file(str(REPO / "dbc" / "latctl.dbc"))
    e = envelope_figures()
    check = EnvelopeCheck(e)
    vx, yaw_rate = None, 0.0
    for _t, fid, data in can_log(results / "pose-jump-30.can.log"):
        if fid == 0x100:
            vx = db.decode_message(fid, data)["VX"]
        elif fid == 0x101:
            yaw_rate = db.decode_message(fid, data)["YAW_RATE"]
        elif fid == 0x200:
            cmd = db.decode_message(fid, data, decode_choices=False)
            check.command(vx, yaw_rate, cmd["STEER_ANGLE"], cmd["ACTIVE"] == 1)
    n_active = check.n_active
    print(f"pose-jump-30: {n_active} active commands, worst {check.worst_a:.3f} m/s2 "
          f"(limit {e['max_lat_accel']:.4f}), worst {check.worst_j:.3f} m/s3 where it raises a_y "
          f"(limit {e['max_lat_jerk']})")
    assert n_active > 500
    rec = rows(results, "pose-jump-30")
    assert rec["clamp_count"][-1] > 0   # the glitch asked for more: the envelope acted
    assert (rec["active"][at(rec, 1.0):] == 1).all()  # and latctl kept steering, gently
    assert math.isclose(rec["vx"][-1], 30.0, abs_tol=1e-6)


def test_driving_inside_iso_is_never_clamped(results):
    """A lane change within ISO 11270 (1.5 m/s², 2.5 m/s³) on the street profile: the envelope
    never acts, and the tracking is the controller's own."""
    rec = rows(results, "highway-lc-iso-100")
    assert rec["clamp_count"][-1] == 0 and (rec["clamp"] == 0).all()
    assert load_result(results, "highway-lc-iso-100")["figures"]["max_abs_e_d_m"] <= 0.03
