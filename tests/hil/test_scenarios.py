"""The driving scenarios against the real latctld over vcan (results: conftest.hil_results).

Each scenario's own criteria (latctl/scenarios/NAME.py) must pass; on top, the issue's
targets are asserted here with their numbers written out, so loosening a scenario file cannot
quietly pass them: highway lane change at 100 and 120 km/h within 0.03 m, ISO 3888-1 at
60 km/h within 0.10 m, circle steady state within 3 mm, engaging on the curve converges, every
run calm at its end, the commanded steering rate within the controller's limit, no fault,
latctld's frames all valid.

Three of the sweep's random cars (conftest.vcan_draws) driven through latctld on vcan must give
the figures the in-process C cycle gives (the sweep's engine) within 1 mm, cycle by cycle.
"""
import csv
import json

import numpy as np
import pytest

from conftest import (DRIVING, REALTIME_DRIVING, VCAN_DRAW_SCENARIO, VCAN_DRAWS, draw_dir,
                      load_result, result_name)

TARGET_MAX_E_D_M = {"highway-dlc-100": 0.03, "highway-dlc-120": 0.03, "iso-dlc-60": 0.10}
CIRCLE_STEADY_E_D_M = 0.003
DRAW_MATCH_M = 1e-3             # vcan vs in-process C cycle, max|e_d| and every cycle's e_d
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
    if name == "circle-engage":  # converged on the circle, and calm there
        assert f["steady_max_abs_e_d_m"] <= 0.02
        assert f["settle_max_abs_e_d_m"] <= 0.02


def _e_d_column(csv_path):
    with csv_path.open(newline="") as f:
        return np.array([float(r["e_d_true"]) for r in csv.DictReader(f)])


@pytest.mark.parametrize("draw", VCAN_DRAWS)
def test_sweep_draw_on_vcan_matches_the_in_process_cycle(vcan_draws, draw):
    from latctl.scenarios import registry, runner, sweep

    out = draw_dir(draw)
    doc = json.loads((out / f"{VCAN_DRAW_SCENARIO}.json").read_text())
    assert doc["mode"] == "lockstep" and doc["notes"]["latctld_exit"] == 0
    opts = runner.RunOptions(vehicle=out / "vehicle.toml", table=out / "table.bin",
                             mode="offline", mismatch=sweep.MISMATCH,
                             warmup_samples=int(doc["notes"]["warmup_answers"]))
    res = runner.run_offline(registry.get(VCAN_DRAW_SCENARIO), opts)
    vcan_e_d = _e_d_column(out / f"{VCAN_DRAW_SCENARIO}.csv")
    assert len(vcan_e_d) == len(res.e_d)
    assert abs(doc["figures"]["max_abs_e_d_m"] - res.figures.max_abs_e_d_m) <= DRAW_MATCH_M
    assert float(np.max(np.abs(vcan_e_d - res.e_d))) <= DRAW_MATCH_M
    print(f"draw {draw}: vcan max|e_d| {doc['figures']['max_abs_e_d_m']:.5f} m, in-process "
          f"{res.figures.max_abs_e_d_m:.5f} m, worst cycle difference "
          f"{float(np.max(np.abs(vcan_e_d - res.e_d))):.2e} m")
    assert doc["diverged"] is None and res.notes["diverged"] is None, doc["diverged"]
