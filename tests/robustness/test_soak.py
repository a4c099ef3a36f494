"""Soak: one latctld (lock-step) against the emulator, driving the scenarios in a loop for
$ROBUSTNESS_SOAK_S seconds of wall time (`make soak`: SOAK_MINUTES, default 30; test-robustness:
2 minutes). Every few seconds latctld's VmRSS and open fds are sampled from /proc; the curve goes
to $ROBUSTNESS_OUT/soak_rss.csv and the figures to soak.json.

Passes when: memory is flat (no growth after the first tenth of the run beyond a page-level
noise bound), the fd count never changes, no fault is reported that was not injected (nothing
is injected: every LATCTL_STATUS after the first engagement has FAULTS = 0 and every output
frame has a good CRC and counter), and the cycle timing is stable: the time from each sample's
POSE_HEADING to its STEERING_CMD (kernel stamps, rig.ReactionProbe), per scenario, has a median
in that scenario's last run within 2x + 1 ms of its first run (the VM shares a loaded host, and
the scenarios differ in search cost, hence per scenario), and late cycles (beyond one cycle
time) stay within the bus-load test's bound over the whole run.
"""

from __future__ import annotations

import csv
import itertools
import json
import os
import threading
import time
from pathlib import Path

import numpy as np

import rig
from test_bus_load import MAX_LATE_FRACTION, out_dir

SCENARIOS = ("straight-offset", "circle-r50", "s-curve", "iso-dlc-60")
SAMPLE_EVERY_S = 3.0
RSS_GROWTH_KB = 64          # allowed VmRSS growth after the first tenth of the run
HEARTBEAT_CYCLES = 20       # the planner republishes every 200 ms (stale age: 1 s)


def proc_figures(pid: int) -> tuple[int, int]:
    """(VmRSS kB, open fds) of a running process."""
    rss = next(int(ln.split()[1]) for ln in Path(f"/proc/{pid}/status").read_text().splitlines()
               if ln.startswith("VmRSS:"))
    return rss, len(os.listdir(f"/proc/{pid}/fd"))


class Sampler(threading.Thread):
    def __init__(self, pid: int) -> None:
        super().__init__(daemon=True)
        self.pid = pid
        self.rows: list[tuple[float, int, int]] = []
        self.quit = threading.Event()
        self.t0 = time.monotonic()

    def run(self) -> None:
        while True:
            rss, fds = proc_figures(self.pid)
            self.rows.append((round(time.monotonic() - self.t0, 2), rss, fds))
            if self.quit.wait(SAMPLE_EVERY_S):
                return


def test_soak(tmp_path, traj_name):
    from latctl.emulator.canio import NO_INJECTION, FrameCodec, VehicleBus, output_ids
    from latctl.emulator.drive import CanController, run_lockstep
    from latctl.scenarios import registry, runner

    soak_s = float(os.environ.get("ROBUSTNESS_SOAK_S", "120"))
    opts = runner.RunOptions(table=rig.TABLE_FILE)
    first_path, _ = runner.prepare(registry.get(SCENARIOS[0]))
    # One latctld drives every scenario, so one vehicle file: they all ask for the same profile
    # (Scenario.vehicle, the track envelope: straight-offset engages 1.65 m off the path, beyond
    # sedan.toml's 1.0 m), given to latctld as run_can gives it; the emulated car stays opts'.
    profiles = {registry.get(n).vehicle for n in SCENARIOS}
    assert len(profiles) == 1, f"the soak's scenarios ask for different profiles: {profiles}"
    daemon_vehicle = runner.scenario_options(registry.get(SCENARIOS[0]), opts).vehicle
    codec = FrameCodec()
    with rig.latctld(tmp_path, traj_name, points=first_path.as_array(), rx_ids=output_ids(codec),
                     trigger="frame", engage_hold_ms=500, traj_stale_ms=1000, trace=False,
                     extra=("--vehicle", daemon_vehicle, "--table", opts.table)) as on_vcan:
        traj, d = on_vcan.traj, on_vcan.daemon
        sampler = Sampler(d.pid)
        sampler.start()
        runs = []
        bad = []
        engaged = False
        deadline = time.monotonic() + soak_s
        with rig.ReactionProbe() as probe:
            ctl = CanController(VehicleBus(bus=on_vcan.bus, codec=codec))
            for name in itertools.cycle(SCENARIOS):
                left = deadline - time.monotonic()
                if left <= 0:
                    break
                sc = registry.get(name)
                path, init = runner.prepare(sc)
                traj.publish(path.as_array())

                def heartbeat(k, t):
                    if k % HEARTBEAT_CYCLES == 0 and k > 0:
                        traj.touch()
                    return NO_INJECTION

                # lock-step: a scenario's wall time is unknown in advance, so it runs whole
                n0 = len(probe.latency_s)
                rec = run_lockstep(runner.make_plant(sc, opts, init), ctl, sc.duration_s,
                                   injector=heartbeat).array()
                active = rec["active"] > 0.5
                engaged = engaged or bool(active.any())
                after = np.maximum.accumulate(active) if not runs else np.ones_like(active)
                faults = rec["faults"][after.astype(bool)].astype(int)
                if (faults != 0).any() or (rec["frames_ok"] < 0.5).any() or \
                        (rec["answered"] < 0.5).any():
                    bad.append(f"{name} run {len(runs)}: faults "
                               f"{sorted({rig.fault_names(f) for f in faults if f})}, "
                               f"{int((rec['frames_ok'] < 0.5).sum())} bad frames, "
                               f"{int((rec['answered'] < 0.5).sum())} unanswered")
                time.sleep(0.3)  # the probe's last frames
                runs.append({"scenario": name, "cycles": len(rec["t"]),
                             "deadline": probe.figures(n0, len(probe.latency_s)),
                             "max_abs_lat_error_m": float(np.nanmax(np.abs(rec["lat_error"])))})
        sampler.quit.set()
        sampler.join(10)
        rep = d.stop()

    with open(out_dir() / "soak_rss.csv", "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["t_s", "vmrss_kb", "fds"])
        w.writerows(sampler.rows)
    n = len(probe.latency_s)
    timing = {name: (next(r["deadline"] for r in runs if r["scenario"] == name),
                     next(r["deadline"] for r in reversed(runs) if r["scenario"] == name))
              for name in {r["scenario"] for r in runs}}
    settled = sampler.rows[max(1, len(sampler.rows) // 10):]
    rss = [r[1] for r in settled]
    figures = {
        "wall_s": round(soak_s, 1), "scenario_runs": len(runs), "cycles": n,
        "rss_kb_first": sampler.rows[0][1], "rss_kb_settled_min": min(rss),
        "rss_kb_max": max(r[1] for r in sampler.rows), "rss_kb_last": sampler.rows[-1][1],
        "fds_first": sampler.rows[0][2], "fds_settled": sorted({r[2] for r in settled}),
        "samples": len(sampler.rows), "deadline_all": probe.figures(),
        "median_ms_first_last_run": {k: (a["median_ms"], b["median_ms"])
                                     for k, (a, b) in timing.items()},
        "latctld_stop": rep.line("latctld: stopped"), "runs": runs,
    }
    (out_dir() / "soak.json").write_text(json.dumps(figures, indent=1))
    print(json.dumps({k: v for k, v in figures.items() if k != "runs"}, indent=1))

    assert rep.returncode == 0, rep.log
    assert engaged, "latctld never engaged"
    assert not bad, "\n".join(bad[:10])
    assert len(sampler.rows) >= 10, "too few samples of the process"
    assert max(rss) - rss[0] <= RSS_GROWTH_KB, f"VmRSS grew: {rss}"
    assert len(figures["fds_settled"]) == 1, f"fd count changed: {sampler.rows}"
    for name, (first_run, last_run) in timing.items():
        assert last_run["median_ms"] <= 2.0 * first_run["median_ms"] + 1.0, (name, figures)
    assert figures["deadline_all"]["late"] <= MAX_LATE_FRACTION * n, figures
    assert " 0 rejected, 0 unpaired pose halves, 0 rx queue drops, 0 tx errors" in \
        figures["latctld_stop"], rep.log
