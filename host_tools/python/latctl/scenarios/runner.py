"""Run a scenario: offline (latctld's own C cycle in-process, liblatctl_sim.so, or the float64
reference controller) or against the real latctld over CAN (lock-step or real time), then
figures, pass/fail, JSON, CSV and PNG. Every run is watched for divergence (diverge.py): a car
more than 5 m off its path, or a signal outside its DBC range, stops the run as a failure."""
from __future__ import annotations

import csv
import json
import math
import os
import shutil
import signal
import tempfile
import time
from collections.abc import Callable
from dataclasses import dataclass, field, replace
from pathlib import Path

import numpy as np

from .. import vehicle
from ..emulator.actuator import ActuatorParams
from ..emulator.bicycle import BicycleParams, BicycleState, steady_turn
from ..emulator.canio import (NO_INJECTION, FrameCodec, Injection, Reply, VehicleBus,
                              output_ids, repo_root)
from ..emulator.eps import EpsPlant
from ..emulator.drive import COLUMNS, CanController, Recording, run_lockstep, run_realtime
from ..emulator.plant import Mismatch, Plant, PlantConfig
from ..emulator.sensors import SensorNoise
from ..harness import DaemonError, LatctldOnVcan, LatctldProcess
from ..paths import Path2D
from . import faultcheck, metrics, trajfaults, vehicles
from .base import RunContext, Scenario
from .diverge import DivergenceWatch

MODES = ("lockstep", "realtime", "offline", "reference")


@dataclass
class RunOptions:
    vehicle: Path = field(default_factory=lambda: repo_root() / "tables" / "sedan.toml")
    plant_vehicle: Path | None = None     # the emulated car's file (default: `vehicle`)
    table: Path = field(default_factory=lambda: repo_root() / "build" / "tables" / "sedan.bin")
    latctld: Path = field(default_factory=lambda: repo_root() / "build" / "bin" / "latctld")
    can: str = "vcan0"
    # lockstep/realtime: latctld over CAN; offline: its C cycle in-process (liblatctl_sim.so);
    # reference: the float64 Python reference controller in-process (for tuning)
    mode: str = "lockstep"
    realtime_hz: float = 100.0            # real time: latctld --rate and the sample rate
    # the emulated EPS is the plant vehicle file's; these ActuatorParams fields override it
    actuator_overrides: dict[str, float] = field(default_factory=dict)
    mismatch: Mismatch = field(default_factory=Mismatch)  # the car vs. its vehicle file
    noise: bool = False
    tuning: dict[str, object] = field(default_factory=dict)  # reference: VehicleFile overrides
    warmup_samples: int = 1               # offline: samples before the run (as run_can's warm-up)


@dataclass
class RunResult:
    scenario: Scenario
    mode: str
    path: Path2D
    rec: dict[str, np.ndarray]
    figures: metrics.Figures
    failures: list[str]
    e_d: np.ndarray
    e_phi: np.ndarray
    delta_ff: np.ndarray | None
    notes: dict[str, object] = field(default_factory=dict)

    @property
    def passed(self) -> bool:
        return not self.failures


def prepare(sc: Scenario) -> tuple[Path2D, BicycleState]:
    """The path in the map frame and the vehicle's start state."""
    path = sc.path().moved(*sc.origin)
    th = float(path.theta[0])
    x0 = float(path.x[0]) - math.sin(th) * sc.start_offset_m
    y0 = float(path.y[0]) + math.cos(th) * sc.start_offset_m
    return path, BicycleState(x_m=x0, y_m=y0, phi_rad=th + sc.start_heading_rad)


def plant_config(opts: RunOptions) -> PlantConfig:
    """The emulated car: the plant vehicle file's chassis and EPS, the overrides, the mismatch."""
    pv = opts.plant_vehicle or opts.vehicle
    act = replace(ActuatorParams.from_vehicle(vehicle.load(pv)), **opts.actuator_overrides)
    params, act = opts.mismatch.apply(BicycleParams.from_vehicle_file(pv), act)
    noise = SensorNoise.typical() if opts.noise else SensorNoise()
    return PlantConfig(vehicle=params, actuator=act, noise=noise)


def scenario_options(sc: Scenario, opts: RunOptions) -> RunOptions:
    """A scenario with a vehicle profile of its own (Scenario.vehicle, e.g. the track profile
    sedan-track.toml: a wider safety envelope) gives the controller a copy of the run's vehicle
    file with the profile's overlay (vehicles.apply_profile: the keys the profile changes
    relative to sedan.toml, never a table key), with the run's own table; the emulated car stays
    the run's file."""
    if sc.vehicle is None:
        return opts
    return replace(opts, vehicle=vehicles.apply_profile(opts.vehicle,
                                                        repo_root() / "tables" / sc.vehicle),
                   plant_vehicle=opts.plant_vehicle or opts.vehicle)


def make_plant(sc: Scenario, opts: RunOptions, initial: BicycleState) -> Plant:
    cfg = plant_config(opts)
    delta0 = 0.0
    if sc.start_cornering:
        kappa0 = float(sc.path().kappa[0])
        v0 = sc.speed(0.0)
        initial.vy_m_s, initial.yaw_rate_rad_s, delta0 = steady_turn(cfg.vehicle, v0, kappa0)
        initial.phi_rad -= math.atan2(initial.vy_m_s, v0)  # the velocity, not the body, is
                                                           # tangent to the path
    plant = Plant(cfg, initial, sc.speed, delta0)
    return EpsPlant(plant, sc.eps) if sc.eps is not None else plant  # type: ignore[return-value]


def finish(sc: Scenario, mode: str, path: Path2D, rec: dict[str, np.ndarray],
           delta_ff: np.ndarray | None, extra_failures: list[str] | None = None,
           notes: dict[str, object] | None = None, stopped: str | None = None) -> RunResult:
    """Figures and pass/fail; `stopped` (the divergence watch's reason) is a failure of its
    own and notes["diverged"]."""
    fig, e_d, e_phi = metrics.figures(sc, path, rec)
    fails = ([stopped] if stopped else []) + metrics.check(sc.criteria, fig) \
        + list(extra_failures or [])
    notes = dict(notes or {}, diverged=stopped)
    return RunResult(sc, mode, path, rec, fig, fails, e_d, e_phi, delta_ff, notes)


def run_offline(sc: Scenario, opts: RunOptions) -> RunResult:
    """No bus, no daemon: opts.mode "offline" drives latctld's own C cycle in-process (the
    same frames as over vcan, lock-step), "reference" the float64 reference controller."""
    opts = scenario_options(sc, opts)
    path, init = prepare(sc)
    plant = make_plant(sc, opts, init)
    if opts.mode == "reference":
        from ..emulator.offline import ReferenceController  # scipy: slow to import in the VM

        vf = replace(vehicle.load(opts.vehicle), **opts.tuning)  # type: ignore[arg-type]
        ctl = ReferenceController(vf, path.as_array())
        rec = run_lockstep(plant, ctl, sc.duration_s,
                           watch=DivergenceWatch(path, ctl.codec))
        return finish(sc, opts.mode, path, rec.array(), np.array(ctl.delta_ff),
                      stopped=rec.stopped)
    from ..emulator.c_cycle import SimBus

    sim = SimBus(opts.vehicle, opts.table, path.as_array())
    with VehicleBus(bus=sim) as bus:
        for _ in range(opts.warmup_samples):  # latctld has seen these before the run starts
            bus.send_sample(plant.measure())
            while bus.receive(0.0) is not None:
                pass
        rec = run_lockstep(plant, CanController(bus), sc.duration_s,
                           watch=DivergenceWatch(path, bus.codec))
    data = rec.array()
    ff = sim.delta_ff[opts.warmup_samples:opts.warmup_samples + len(data["t"])]
    return finish(sc, opts.mode, path, data, ff, stopped=rec.stopped,
                  notes={"warmup_answers": opts.warmup_samples})


def table_for_rate(opts: RunOptions, hz: float, work_dir: Path) -> tuple[Path, Path]:
    """(vehicle file, table) for a run at `hz`: the given ones when their ts is 1/hz, else a
    copy of the vehicle file with ts = 1/hz and a table made from it (latctl-table gen)."""
    ts = 1.0 / hz
    if abs(vehicle.load(opts.vehicle).ts - ts) <= 1e-6 * ts:
        return opts.vehicle, opts.table
    vf = vehicles.write_variant(opts.vehicle, work_dir / f"{opts.vehicle.stem}-{hz:g}hz.toml",
                                {"ts": ts})
    table = vf.with_suffix(".bin")
    ok, msg = vehicles.make_table(vf, table)
    if not ok:
        raise DaemonError(f"no table for {hz:g} Hz: {msg}")
    return vf, table


CSV_EXTRA = ("e_d_true", "e_phi_true", "delta_ff")


def result_stem(sc: Scenario, mode: str) -> str:
    """NAME, or NAME-realtime for a lock-step scenario run in real time."""
    return f"{sc.name}-realtime" if mode == "realtime" and not sc.realtime_only else sc.name


def write_outputs(res: RunResult, out_dir: Path, plot: bool = True) -> dict[str, Path]:
    """<name>.json (figures, criteria, pass/fail), <name>.csv (every cycle) and, with `plot`,
    <name>.png (matplotlib is slow to import in the VM: `plot_outputs` makes it later)."""
    out_dir.mkdir(parents=True, exist_ok=True)
    files = {k: out_dir / f"{result_stem(res.scenario, res.mode)}.{k}" for k in ("json", "csv")}
    name = res.scenario.name
    doc = {"scenario": name, "description": res.scenario.description, "mode": res.mode,
           "passed": res.passed, "failures": res.failures,
           "diverged": res.notes.get("diverged"),
           "figures": res.figures.as_dict(), "notes": res.notes,
           "criteria": dict(vars(res.scenario.criteria))}
    files["json"].write_text(json.dumps(doc, indent=2) + "\n")
    n = len(res.rec["t"])
    ff = np.full(n, np.nan)
    if res.delta_ff is not None:
        ff[:min(n, len(res.delta_ff))] = res.delta_ff[:n]
    with files["csv"].open("w", newline="") as f:
        w = csv.writer(f)
        w.writerow(list(COLUMNS) + list(CSV_EXTRA))
        for i in range(n):
            w.writerow([f"{res.rec[c][i]:.9g}" for c in COLUMNS]
                       + [f"{v:.9g}" for v in (res.e_d[i], res.e_phi[i], ff[i])])
    if plot and n:
        files["png"] = plot_outputs(files["json"])
    return files


def plot_outputs(json_path: Path) -> Path:
    """NAME.png from NAME.json + NAME.csv (the path is regenerated from the scenario)."""
    from .plot import plot_run  # matplotlib
    from .registry import get

    doc = json.loads(json_path.read_text())
    sc = get(doc["scenario"])
    path, _ = prepare(sc)
    rec = _read_csv_columns(json_path.with_suffix(".csv"))
    png = json_path.with_suffix(".png")
    plot_run(png, f"{sc.name} ({doc['mode']})", path, rec, rec["e_d_true"], rec["e_phi_true"],
             rec["delta_ff"] if np.isfinite(rec["delta_ff"]).any() else None)
    return png


SCRATCH = Path("/dev/shm")
HEARTBEAT_S = 0.2   # republish the trajectory every 200 ms (latctld's stale age is 1 s)
WARMUP_TIMEOUT_S = 30.0


def corrupt_table_copy(table: Path, out_dir: Path) -> Path:
    """A copy of the table with one byte of the gains flipped (its CRC no longer matches)."""
    data = bytearray(table.read_bytes())
    data[len(data) // 2] ^= 0x40
    bad = out_dir / "corrupt-table.bin"
    bad.write_bytes(bytes(data))
    return bad


def _lcm_delta_ff(path: Path) -> np.ndarray:
    """δ_f of every LATCTL_CYCLE record of a latctld LCM log (NaN where the core did not run)."""
    if not path.exists():
        return np.array([])
    import lcm  # the generated types exist once built; offline runs never get here
    from ..lcmtypes.latctl_lcm import cycle_t
    ff = []
    for ev in lcm.EventLog(str(path), "r"):
        if ev.channel == "LATCTL_CYCLE":
            c = cycle_t.decode(ev.data)
            ff.append(c.delta_ff_rad if c.match_index >= 0 else math.nan)
    return np.array(ff)


def _read_csv_columns(path: Path) -> dict[str, np.ndarray]:
    with path.open(newline="") as f:
        rows = list(csv.reader(f))
    if not rows:
        return {}
    head = rows[0]
    data = np.array([[float(v) for v in r] for r in rows[1:] if r], dtype=float)
    data = data.reshape(-1, len(head))
    return {h: data[:, i] for i, h in enumerate(head)}


def run_can(sc: Scenario, opts: RunOptions, work_dir: Path,
            progress: Callable[[int, int], None] | None = None) -> RunResult:
    """Publish the path, start latctld on opts.can, drive the emulator against it, stop it
    (latctl.harness.LatctldOnVcan owns the trajectory, the socket, candump and the daemon)."""
    realtime = opts.mode == "realtime"
    opts = scenario_options(sc, opts)
    path, init = prepare(sc)
    work_dir.mkdir(parents=True, exist_ok=True)
    stem = result_stem(sc, opts.mode)
    # latctld's trace and log go to a tmpfs while it runs: in the VM work_dir is the host's
    # disk over 9p, and a flush there can stall the daemon's loop for tens of milliseconds
    scratch = Path(tempfile.mkdtemp(prefix="latctl-hil-", dir=SCRATCH if SCRATCH.is_dir() else None))
    trace = scratch / f"{stem}.trace.csv"
    hz = sc.realtime_hz or opts.realtime_hz
    dt_s = 1.0 / hz if realtime else 0.01
    # a real-time run at another rate than the vehicle file's ts needs a table made for it
    vehicle_file, table = table_for_rate(opts, hz, scratch) if realtime \
        else (opts.vehicle, opts.table)
    if sc.daemon_table == "corrupt":
        table = corrupt_table_copy(table, work_dir)
    # Every run leaves its LCM telemetry log (latctld --lcm, file provider: no network) and a
    # CAN log of the bus (candump's log format: canplayer, cantools and latctl-replay read it).
    lcm_log = scratch / f"{stem}.lcmlog"
    can_log = scratch / f"{stem}.can.log"
    log_path = scratch / f"{stem}.latctld.log"
    codec = FrameCodec()
    on_vcan = LatctldOnVcan(
        opts.can, log=log_path, latctld=opts.latctld, traj=f"/latctl_hil_{os.getpid()}",
        points=path.as_array(), capacity=len(path) + 16, rx_ids=output_ids(codec),
        # only the DBC's frames: a bus-load test's flood of foreign IDs stays out of the log
        can_log=can_log, can_log_ids=codec.by_id, wait_start=False,
        vehicle=vehicle_file, table=table, trigger="timer" if realtime else "frame",
        trace=trace, rate_hz=hz if realtime else None, lcm=f"file://{lcm_log}?mode=w")
    notes: dict[str, object] = {"latctld": " ".join([str(opts.latctld), *on_vcan.args])}
    extra: list[str] = []
    try:
        with on_vcan:
            daemon, traj = on_vcan.daemon, on_vcan.traj
            bus = VehicleBus(bus=on_vcan.bus, codec=codec)
            heartbeat = {"on": True}
            ctx = RunContext(
                traj_name=traj.name, map_points=path.as_array(),
                publish=lambda: traj.publish(path.as_array()),
                kill_writer_mid_write=lambda: trajfaults.kill_writer_mid_write(traj.name),
                stop_heartbeat=lambda: heartbeat.update(on=False),
                resume_heartbeat=lambda: heartbeat.update(on=True))
            plant = make_plant(sc, opts, init)
            try:
                warm = _warm_up(bus, plant, daemon, realtime)
            except DaemonError:
                if sc.refusal_exit_status is None or daemon.running():
                    raise
                return _refused(sc, opts.mode, path, daemon.returncode, log_path, table, bus)
            notes["warmup_answers"] = warm
            user_inj = sc.injector()

            heartbeat_cycles = max(1, round(HEARTBEAT_S / dt_s))

            def injector(k: int, t: float) -> Injection:
                if sc.event is not None:
                    sc.event(ctx, k)
                if heartbeat["on"] and k % heartbeat_cycles == 0:  # k = 0: fresh at the start
                    traj.touch()
                return user_inj(k, t) if user_inj else NO_INJECTION

            t_run = time.monotonic()
            watch = DivergenceWatch(path, bus.codec)
            rec: Recording
            if realtime:
                rec = run_realtime(plant, bus, sc.duration_s, dt_s, injector=injector,
                                   watch=watch)
            else:
                rec = run_lockstep(plant, CanController(bus), sc.duration_s,
                                   injector=injector, progress=progress, watch=watch)
            notes["wall_s"] = round(time.monotonic() - t_run, 2)
            if realtime:
                notes["late_ticks"] = rec.late_ticks
            daemon.check_running("during the run")
            daemon.send_signal(signal.SIGTERM)
            final = _final_frame(bus)
            rc = daemon.wait(timeout_s=10)
            notes["latctld_exit"] = rc
            if rc != 0:
                extra.append(f"latctld exit status {rc} after SIGTERM (expected 0)")
            if final is None or int(final.signals["ACTIVE"]) != 0:
                extra.append("no final STEERING_CMD with ACTIVE=0 after SIGTERM")
    finally:
        for f in (trace, log_path, lcm_log, can_log):
            if f.exists():
                shutil.move(str(f), str(work_dir / f.name))
        shutil.rmtree(scratch, ignore_errors=True)
    data = rec.array()
    # δ_f for the plots comes from latctld's telemetry. Frame mode: record i is the daemon's
    # i-th closed sample, the warm-up ones first; timer mode: records are one period apart
    # from the daemon's start.
    ff = _lcm_delta_ff(work_dir / lcm_log.name)
    skip = warm if not realtime else int(round((t_run - daemon.started_at) / dt_s))
    delta_ff = ff[skip:skip + len(data["t"])] if len(ff) else None
    extra += faultcheck.check(sc, data, rec.commands, vehicle.load(opts.vehicle).max_steer_rate,
                              notes, dt_s)
    notes["cycle_s"] = dt_s
    return finish(sc, opts.mode, path, data, delta_ff, extra, notes, stopped=rec.stopped)


def _refused(sc: Scenario, mode: str, path: Path2D, rc: int, log_path: Path, table: Path,
             bus: VehicleBus) -> RunResult:
    """latctld exited at start: right if with the expected status, a message naming the
    table, and no ACTIVE=1 frame on the bus."""
    message = log_path.read_text(errors="replace").strip()
    fails = []
    if rc != sc.refusal_exit_status:
        fails.append(f"latctld exit status {rc}, expected {sc.refusal_exit_status}")
    if table.name not in message:
        fails.append(f"latctld's message does not name the table: {message!r}")
    while (r := bus.receive(0.2)) is not None:
        if r.name == "STEERING_CMD" and int(r.signals["ACTIVE"]) == 1:
            fails.append("a STEERING_CMD with ACTIVE=1 was sent")
            break
    empty = {c: np.zeros(0) for c in COLUMNS}
    return finish(sc, mode, path, empty, None, fails,
                  {"latctld_exit": rc, "latctld_message": message.splitlines()[-1:]})


def _warm_up(bus: VehicleBus, plant: Plant, daemon: LatctldProcess, realtime: bool) -> int:
    """Once latctld listens (its start line): frame mode, offer the start sample every 0.1 s
    (the vehicle does not move) and count the answered ones; timer mode, wait for its first
    LATCTL_STATUS."""
    deadline = time.monotonic() + WARMUP_TIMEOUT_S
    daemon.wait_started(WARMUP_TIMEOUT_S)
    answered = 0
    while time.monotonic() < deadline:
        daemon.check_running("at start")
        if realtime:
            r = bus.receive(0.1)
            if r is not None and r.name == "LATCTL_STATUS":
                return 0
            continue
        bus.send_sample(plant.measure())
        r = bus.receive(0.1)
        if r is not None:
            answered += 1
            while bus.receive(0.05) is not None:  # its companion frame
                pass
            return answered
    raise daemon.failure(f"latctld did not answer within {WARMUP_TIMEOUT_S:g} s")


def _final_frame(bus: VehicleBus, timeout_s: float = 5.0) -> Reply | None:
    """The last STEERING_CMD latctld sends before it exits."""
    last = None
    deadline = time.monotonic() + timeout_s
    while time.monotonic() < deadline:
        r = bus.receive(0.3)
        if r is None:
            if last is not None:
                break
            continue
        if r.name == "STEERING_CMD":
            last = r
    return last
