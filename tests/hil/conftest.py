"""One VM boot runs every HIL scenario against the real latctld (test_scenarios.py and
test_faults.py read its results): booting the TCG VM and importing numpy inside it costs about a
minute, so it is paid once.

The results directory is build/hil/ (kept after the run: NAME.json, .csv, .trace.csv,
.latctld.log, and NAME.png made on the host afterwards).

A second boot (fixture vcan_draws) runs three of the robustness sweep's random cars through
latctld on vcan, each with its own vehicle file and table and the sweep's model mismatch, in
build/hil/draws/NNNN/: test_scenarios.py compares them with the in-process C cycle.
"""
from __future__ import annotations

import json
import subprocess
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[2]
VCAN_RUN = REPO / "build" / "bin" / "vcan-run"
SCENARIO_CLI = REPO / ".venv" / "bin" / "latctl-scenario"
OUT = REPO / "build" / "hil"
VM_TIMEOUT_S = 2400

# lock-step unless the scenario itself needs the timer (fault-pose-stop, at its own 20 Hz);
# plus one driving scenario in real time, so the timer trigger and a wall-clock vehicle are
# covered too
DRIVING = ["straight-offset", "circle-r50", "iso-dlc-60", "highway-dlc-100", "highway-dlc-120",
           "s-curve", "speed-ramp", "creep", "circle-engage", "straight-offset-30"]
REALTIME_DRIVING = ["s-curve"]
REALTIME_HZ = 20  # what the Python emulator keeps in the TCG VM (a slipped run is repeated)
FAULTS = ["fault-pose-stop", "fault-bad-checksum", "fault-frozen-counter", "fault-speed-range",
          "fault-traj-killed", "fault-traj-stale", "fault-table-invalid"]
# vehicle integration (issue 12; tests/hil/test_integration.py): ENGAGE, the driver, the EPS,
# the actuator monitor, the two new timeouts, the envelope in a 2 m pose jump at 30 m/s
INTEGRATION = ["engage-toggle", "driver-override", "driver-fight", "eps-temp-fault",
               "eps-perm-fault", "actuator-stuck", "actuator-slowed", "steering-status-timeout",
               "adas-request-timeout", "pose-jump-30", "highway-lc-iso-100"]


def result_name(name: str, realtime: bool = False) -> str:
    return f"{name}-realtime" if realtime else name


@pytest.fixture(scope="session")
def hil_results() -> Path:
    OUT.mkdir(parents=True, exist_ok=True)
    for old in OUT.glob("*.json"):
        old.unlink()
    names = DRIVING + [f"{n}:realtime" for n in REALTIME_DRIVING] + FAULTS + INTEGRATION
    # this checkout's package first, whatever tree the venv's editable install points at (a
    # second clone sharing the venv re-points it: the run would test that tree)
    proc = subprocess.run([str(VCAN_RUN), "--timeout", str(VM_TIMEOUT_S), "--", "env",
                           f"PYTHONPATH={REPO / 'host_tools' / 'python'}",
                           str(SCENARIO_CLI), "run", *names, "--realtime-hz", str(REALTIME_HZ),
                           "--no-plot", "--out", str(OUT)],
                          cwd=REPO, capture_output=True, text=True, timeout=VM_TIMEOUT_S + 120)
    (OUT / "vm-run.log").write_text(proc.stdout + proc.stderr)
    # 0: all passed, 1: some failed (the tests say which); anything else is a broken set-up
    assert proc.returncode in (0, 1), f"HIL run failed ({proc.returncode}):\n{proc.stderr[-3000:]}"
    subprocess.run([str(SCENARIO_CLI), "plot", str(OUT)], cwd=REPO, check=True,
                   capture_output=True)
    print(proc.stdout[-4000:])
    return OUT


def load_result(out: Path, name: str) -> dict:
    path = out / f"{name}.json"
    assert path.exists(), f"{name}: no result (see {out / 'vm-run.log'})"
    return json.loads(path.read_text())


# three draws of `make sweep` (seed 1), in the sweep's mismatch case: understeering ones (draws 1
# and 2 oversteer with critical speeds of 16–17 m/s and diverge at 100 km/h, the sweep's known
# limit; a divergence would still be compared, but this test wants converging runs to match)
VCAN_DRAW_SEED = 1
VCAN_DRAWS = (0, 4, 8)
VCAN_DRAW_SCENARIO = "highway-dlc-100"
DRAWS_OUT = OUT / "draws"


def draw_dir(index: int) -> Path:
    return DRAWS_OUT / f"{index:04d}"


@pytest.fixture(scope="session")
def vcan_draws() -> Path:
    """Vehicle file + table of each draw made on the host (latctl-table gen), then one VM boot
    runs VCAN_DRAW_SCENARIO for each through latctld, lock-step, with the mismatch plant."""
    from latctl.scenarios import sweep, vehicles

    m = sweep.MISMATCH
    runs = []
    for d in sweep.draws(max(VCAN_DRAWS) + 1, VCAN_DRAW_SEED):
        if d.index not in VCAN_DRAWS:
            continue
        out = draw_dir(d.index)
        for old in out.glob("*.json"):
            old.unlink()
        vf = vehicles.write_variant(sweep.BASE_VEHICLE, out / "vehicle.toml", d.vehicle_values())
        ok, msg = vehicles.make_table(vf, out / "table.bin", sweep.TABLE_MAX_BYTES)
        assert ok, f"draw {d.index}: latctl-table gen refused: {msg}"
        runs.append(f"{SCENARIO_CLI} run {VCAN_DRAW_SCENARIO} --vehicle {vf} "
                    f"--table {out / 'table.bin'} --plant-m {m.m!r} --plant-iz {m.iz!r} "
                    f"--plant-extra-delay-ms {m.extra_delay_s * 1000.0!r} --no-plot --out {out}")
    # each run's own status is in its JSON (1 = a criterion failed); `true` keeps the boot's
    proc = subprocess.run([str(VCAN_RUN), "--timeout", str(VM_TIMEOUT_S), "--", "bash", "-c",
                           "; ".join(runs + ["true"])],
                          cwd=REPO, capture_output=True, text=True, timeout=VM_TIMEOUT_S + 120)
    (DRAWS_OUT / "vm-run.log").write_text(proc.stdout + proc.stderr)
    assert proc.returncode == 0, f"VM run failed ({proc.returncode}):\n{proc.stderr[-3000:]}"
    return DRAWS_OUT
