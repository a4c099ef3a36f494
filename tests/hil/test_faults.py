"""The fault scenarios end to end on vcan (results: conftest.hil_results).

latctl/scenarios/faultcheck.py checks the documented reaction on every recorded cycle (never
ACTIVE with a fault bit, no STEERING_CMD jump beyond the rate limit, the angle held while
inactive, detection and recovery within budget); here the budgets are restated from the issue
and latctld's documentation: CRC and range errors in the very cycle of the bad frame, a pose gap
within one cycle of its 3-cycle timeout, a frozen counter by the fifth repeat, a stale
trajectory within a cycle of its 1 s age; recovery after the 500 ms engage hold.
"""
import pytest

from conftest import FAULTS, load_result

DETECT_BUDGET = {  # cycles from the first bad input to ACTIVE=0 with the fault bit
    "fault-bad-checksum": 0,
    "fault-speed-range": 0,
    "fault-frozen-counter": 5,
    "fault-pose-stop": 3 + 1 + 1,        # timeout age, one cycle, real-time jitter
    "fault-traj-killed": 90 + 2,         # last publish 10 cycles before, stale after 100
    "fault-traj-stale": 90 + 2,
}
RECOVER_BUDGET_S = 0.5 + 0.25           # engage hold 500 ms, counter/timeout resync


@pytest.mark.parametrize("name", FAULTS)
def test_fault_reaction(hil_results, name):
    doc = load_result(hil_results, name)
    assert doc["passed"], f"{name}: " + "; ".join(doc["failures"])
    notes = doc["notes"]
    if name == "fault-table-invalid":
        if doc["figures"]["cycles"] == 0:  # latctld refused to start
            assert notes["latctld_exit"] == 2
        else:
            assert doc["figures"]["engaged_at_s"] is None
        return
    detects = {k: v for k, v in notes.items() if k.startswith("detect_cycles@")}
    recovers = {k: v for k, v in notes.items() if k.startswith("recover_s@")}
    assert detects and len(detects) == len(recovers), notes
    for k, v in detects.items():
        assert v <= DETECT_BUDGET[name], f"{k} = {v}"
    for k, v in recovers.items():
        assert v <= RECOVER_BUDGET_S, f"{k} = {v} s"
    assert doc["figures"]["bad_frames"] == 0
    assert notes["latctld_exit"] == 0
    if doc["mode"] == "realtime":
        assert notes["late_ticks"] <= 0.02 * doc["figures"]["cycles"]
