"""A bus flooded with foreign frames at full rate (cangen -g 0, can-utils) while the emulator
drives a scenario against latctld: every cycle still meets its deadline within the bound
below, no input is misread, and the controller's figures are those of the unloaded run.

The flood is on IDs latctld must not take, chosen at its kernel filter's edges: a standard ID
outside the input range (0x0FF, which also wins arbitration over ours on a real bus), extended
frames whose 29-bit ID is numerically VEHICLE_SPEED's (0x100), and remote frames on YAW_RATE's
ID (0x101). A socket that passed any of them would count a rejected frame or a fault.
cangen runs at nice 19: on vcan "full rate" is whatever the CPU gives it, and the VM has two
emulated CPUs that the emulator (Python) also needs; it still sends in every idle moment, i.e.
around each of our frames. The rate reached is in the figures.

The run is lock-step (`--trigger frame`): in the TCG VM timer mode measures the host's
scheduling, not the daemon (platform/linux/daemon/README.md, "Measured"). The deadline is the time
from a sample's POSE_HEADING to its STEERING_CMD, both stamped by the kernel (rig.ReactionProbe):
it must stay under one cycle time (10 ms). Figures go to $ROBUSTNESS_OUT/bus_load.json.
"""

from __future__ import annotations

import json
import os
import subprocess
import time
from pathlib import Path

import pytest

import rig

SCENARIO = "iso-dlc-60"
FLOODS = (["-I", "0FF", "-L", "8", "-D", "r"],
          ["-e", "-I", "100", "-L", "8", "-D", "i"],
          ["-R", "-I", "101", "-L", "0"])
# Deadline bounds. A cycle is late when its STEERING_CMD comes more than one cycle time after
# its sample. In the TCG VM on the shared, loaded 2-core host the daemon alone is late now and
# then (the host deschedules the VM's CPUs); measured unloaded runs: 0.1 % to 5.6 % late. The
# flood, six times the frame rate a 500 kbit/s bus can carry, adds softirq work that every
# received frame waits behind, ours too: measured 2.6 % late, p99 18 ms, against 0.1 % unloaded
# minutes before. Bounds: in both runs the median cycle meets its deadline and at most 15 % are
# late; the flood adds at most 2x + 5 points to the unloaded late fraction and 2x + 1 ms to
# its median. (This directory's README has the figures.)
MEDIAN_FACTOR, MEDIAN_SLACK_MS = 2.0, 1.0
LATE_FACTOR, LATE_SLACK = 2.0, 0.05
MAX_LATE_FRACTION = 0.15
# The same lock-step run twice differs only by when latctld engages: the emulator's warm-up
# offers the start sample on a wall-clock period, so the hold may end a cycle or three apart.
FIGURE_REL_TOL = 0.05
ENGAGE_TOL_S = 0.05


def out_dir() -> Path:
    d = Path(os.environ.get("ROBUSTNESS_OUT", rig.REPO / "build" / "robustness"))
    d.mkdir(parents=True, exist_ok=True)
    return d


def tx_packets() -> int:
    return int(Path(f"/sys/class/net/{rig.IFACE}/statistics/tx_packets").read_text())


class Flood:
    """The cangen processes, started by the run's first progress call (run_can's lock-step
    loop at cycle 0): latctld answers by then and the emulator's socket has its kernel filter
    (python-can sets it only after bind, and a flood frame slipping in before the filter would
    reach the emulator, which is not what is under test here). `rate` is the frames per second
    vcan0 carried meanwhile."""

    def __init__(self) -> None:
        self.procs: list[subprocess.Popen] = []

    def start(self, k: int, n: int) -> None:
        if self.procs:
            return
        self.n0, self.t0 = tx_packets(), time.monotonic()
        self.procs = [subprocess.Popen(["nice", "-n", "19", "cangen", rig.IFACE, "-g", "0", "-i",
                                        *args], stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
                      for args in FLOODS]

    def __enter__(self) -> "Flood":
        return self

    def __exit__(self, *exc) -> None:
        assert self.procs, "the flood never started (the run made no progress call)"
        alive = [p.poll() is None for p in self.procs]
        self.rate = (tx_packets() - self.n0) / (time.monotonic() - self.t0)
        for p in self.procs:
            p.terminate()
            p.wait(10)
        assert all(alive) or exc[0] is not None, \
            f"a cangen stopped: {[p.stderr.read().decode() for p in self.procs]}"


def stop_line(work_dir: Path, stem: str) -> str:
    """latctld's exit summary from the log run_can keeps (frames used, rejected, drops)."""
    text = (work_dir / f"{stem}.latctld.log").read_text()
    return next(ln for ln in text.splitlines() if ln.startswith("latctld: stopped"))


def test_flood_keeps_deadlines_and_figures(tmp_path):
    from latctl.scenarios import registry, runner

    sc = registry.get(SCENARIO)
    opts = runner.RunOptions(table=rig.TABLE_FILE)
    stem = runner.result_stem(sc, opts.mode)
    with rig.ReactionProbe() as quiet_probe:
        quiet = runner.run_can(sc, opts, tmp_path / "unloaded")
    with rig.ReactionProbe() as loaded_probe, Flood() as flood:
        loaded = runner.run_can(sc, opts, tmp_path / "loaded", progress=flood.start)
    a, b = quiet.figures.as_dict(), loaded.figures.as_dict()
    report = {
        "scenario": sc.name, "flood_frames_per_s": round(flood.rate),
        "unloaded": {"deadline": quiet_probe.figures(), "latctld": stop_line(tmp_path / "unloaded", stem), "figures": a},
        "loaded": {"deadline": loaded_probe.figures(), "latctld": stop_line(tmp_path / "loaded", stem), "figures": b},
    }
    (out_dir() / "bus_load.json").write_text(json.dumps(report, indent=1))
    print(json.dumps({k: report[k] for k in ("flood_frames_per_s",)} |
                     {k: report[k]["deadline"] for k in ("unloaded", "loaded")}, indent=1))

    assert flood.rate > 1000, "the flood did not load the bus"
    for name, res in (("unloaded", quiet), ("loaded", loaded)):
        r = report[name]
        assert res.passed, f"{name}: {res.failures}"
        assert r["figures"]["faults_seen"] == 0 and r["figures"]["bad_frames"] == 0, r
        assert " 0 rejected, 0 unpaired pose halves, 0 rx queue drops, 0 tx errors" in \
            r["latctld"], f"{name}: {r['latctld']}"
        dl = r["deadline"]
        assert dl["median_ms"] < rig.CYCLE_S * 1e3, f"{name}: {dl}"
        assert dl["late"] <= MAX_LATE_FRACTION * dl["cycles"], f"{name}: {dl}"
    q, ld = report["unloaded"]["deadline"], report["loaded"]["deadline"]
    assert ld["median_ms"] <= MEDIAN_FACTOR * q["median_ms"] + MEDIAN_SLACK_MS, (q, ld)
    assert ld["late"] / ld["cycles"] <= LATE_FACTOR * q["late"] / q["cycles"] + LATE_SLACK, (q, ld)
    for k in ("max_abs_e_d_m", "rms_e_d_m", "max_abs_e_phi_rad", "max_wheel_rate_rad_s"):
        assert b[k] == pytest.approx(a[k], rel=FIGURE_REL_TOL), k
    for k in ("steady_max_abs_e_d_m", "settle_max_abs_e_d_m"):
        assert b[k] == pytest.approx(a[k], abs=1e-3), k
    assert b["engaged_at_s"] == pytest.approx(a["engaged_at_s"], abs=ENGAGE_TOL_S)
    assert b["cycles"] == a["cycles"]
