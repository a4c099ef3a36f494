"""The driving scenarios against the real latctld over vcan (results: conftest.hil_results).

Each scenario's own criteria (latctl/scenarios/NAME.py) must pass; on top, the issue's
targets are asserted here with their numbers written out, so loosening a scenario file cannot
quietly pass them: highway lane change at 100 and 120 km/h within 0.10 m, ISO 3888-1 at
60 km/h within 0.25 m, circle steady state within 0.01 m, every run calm at its end, the
commanded steering rate within the controller's limit, no fault, latctld's frames all valid.
"""
import pytest

from conftest import DRIVING, REALTIME_DRIVING, load_result, result_name

TARGET_MAX_E_D_M = {"highway-dlc-100": 0.10, "highway-dlc-120": 0.10, "iso-dlc-60": 0.25}
CIRCLE_STEADY_E_D_M = 0.01
MAX_STEER_RATE_RAD_S = 0.41     # the tuned max_steer_rate 0.4 plus one STEER_ANGLE LSB / 10 ms
MAX_REVERSALS = 12              # a double lane change needs ~6; an oscillating loop has dozens

RUNS = [(n, False) for n in DRIVING] + [(n, True) for n in REALTIME_DRIVING]


@pytest.mark.parametrize("name,realtime", RUNS,
                         ids=[result_name(n, rt) for n, rt in RUNS])
def test_driving_scenario(hil_results, name, realtime):
    doc = load_result(hil_results, result_name(name, realtime))
    f = doc["figures"]
    assert doc["mode"] == ("realtime" if realtime else "lockstep")
    assert doc["passed"], f"{name}: " + "; ".join(doc["failures"])
    assert f["engaged_at_s"] is not None, "never ACTIVE"
    assert f["faults_seen"] == 0
    assert f["bad_frames"] == 0
    assert f["max_steer_rate_rad_s"] <= MAX_STEER_RATE_RAD_S
    assert f["steering_reversals"] <= MAX_REVERSALS, "steering oscillates"
    assert doc["notes"]["latctld_exit"] == 0
    if realtime:  # the sample schedule was kept (else the run tested the machine's load)
        assert doc["notes"]["late_ticks"] <= 0.02 * f["cycles"]
    if name in TARGET_MAX_E_D_M:
        assert f["max_abs_e_d_m"] <= TARGET_MAX_E_D_M[name]
    if name == "circle-r50":
        assert f["steady_max_abs_e_d_m"] <= CIRCLE_STEADY_E_D_M
