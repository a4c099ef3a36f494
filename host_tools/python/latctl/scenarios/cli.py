"""latctl-scenario: list and run the HIL scenarios."""
from __future__ import annotations

import argparse
import json
import os
import sys
import tempfile
from pathlib import Path

from ..emulator.c_cycle import SimError
from ..emulator.plant import Mismatch
from . import registry, report, runner, sweep

EPILOG = """\
examples:
  latctl-scenario list
  build/bin/vcan-run -- latctl-scenario run iso-dlc-60 --out build/hil
        the real latctld over vcan, lock-step; writes iso-dlc-60.{json,csv,png}
  build/bin/vcan-run -- latctl-scenario run circle-r50 --realtime
  build/bin/vcan-run -- latctl-scenario run --all --out build/hil
        every scenario (lock-step, the real-time-only ones in real time)
  latctl-scenario run highway-dlc-100 --offline --vehicle car.toml --table car.bin --delay-ms 50
        no bus, no daemon: latctld's own C cycle in-process (build/lib/liblatctl_sim.so), the
        same frames as on vcan; the emulated EPS with 50 ms instead of the file's actuator_delay
  latctl-scenario run highway-dlc-100 --offline --plant-m 1.2 --plant-iz 1.2 --plant-extra-delay-ms 30
        the car heavier and its EPS slower than the vehicle file says (model mismatch)
  latctl-scenario run highway-dlc-120 --reference --q 1,0,1,0 --r 20
        the float64 reference controller in-process instead (tuning without a table)
  build/bin/vcan-run -- latctl-scenario run --all circle-r50:realtime --no-plot --out build/hil
        (NAME:realtime: that one in real time, written as NAME-realtime.*)
  latctl-scenario plot build/hil && latctl-scenario report build/hil
        matplotlib takes a minute to import in the TCG VM: plot on the host afterwards
exit status: 0 all passed, 1 a scenario failed, 2 usage or set-up error
"""


REALTIME_SUFFIX = ":realtime"
REALTIME_ATTEMPTS = 3       # a real-time run whose schedule slipped is repeated up to this often
LATE_TICKS_ALLOWED = 0.02   # fraction of samples sent more than half a period late
CYCLE_OVERRUN = 1 << 11     # FAULTS bit: latctld's timer fired before the last cycle ended


def _floats(text: str) -> tuple[float, ...]:
    try:
        return tuple(float(v) for v in text.split(","))
    except ValueError as e:
        raise argparse.ArgumentTypeError(f"expected numbers separated by commas: {text!r}") from e


def _parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(prog="latctl-scenario", description=__doc__, epilog=EPILOG,
                                formatter_class=argparse.RawDescriptionHelpFormatter)
    sub = p.add_subparsers(dest="cmd", required=True)
    sub.add_parser("list", help="name, description and peak lateral acceleration of each")
    pl = sub.add_parser("plot", help="NAME.png for every NAME.json in the directories")
    pl.add_argument("dirs", nargs="+", type=Path)
    rp = sub.add_parser("report", help="the figures table of every NAME.json in the directories")
    rp.add_argument("dirs", nargs="+", type=Path)
    sw = sub.add_parser("sweep", help="robustness sweep: random vehicles and EPSs through "
                        "latctld's C cycle", epilog=SWEEP_EPILOG,
                        formatter_class=argparse.RawDescriptionHelpFormatter)
    sw.add_argument("--draws", type=int, default=16, help="number of random draws (16)")
    sw.add_argument("--seed", type=int, default=1, help="random seed (1)")
    sw.add_argument("--first", type=int, default=0,
                    help="index of the first draw (draw i is the same whatever --draws is)")
    sw.add_argument("--workers", type=int, default=os.cpu_count() or 1,
                    help="processes (default: one per CPU)")
    sw.add_argument("--dask", metavar="ADDRESS",
                    help="run on the dask.distributed scheduler at ADDRESS instead")
    sw.add_argument("--scenarios", type=lambda t: tuple(t.split(",")),
                    default=sweep.SCENARIOS, help="comma-separated (default: "
                    + ",".join(sweep.SCENARIOS) + ")")
    sw.add_argument("--cases", type=lambda t: tuple(t.split(",")), default=tuple(sweep.CASES),
                    help="nominal,mismatch (default both)")
    sw.add_argument("--vehicle", type=Path, default=sweep.BASE_VEHICLE,
                    help="base vehicle file: weights and defaults (tables/sedan.toml)")
    sw.add_argument("--out", type=Path, default=Path("build/sweep"),
                    help="directory for sweep.json, sweep.png and the draws' files")
    sw.add_argument("--no-plot", action="store_true", help="no sweep.png")
    r = sub.add_parser("run", help="run scenarios", epilog=EPILOG,
                       formatter_class=argparse.RawDescriptionHelpFormatter)
    r.add_argument("names", nargs="*",
                   help=f"scenario names (see list); NAME{REALTIME_SUFFIX} runs that one in real time")
    r.add_argument("--all", action="store_true", help="every scenario")
    mode = r.add_mutually_exclusive_group()
    mode.add_argument("--realtime", action="store_true",
                      help="latctld --trigger timer, samples on a 100 Hz wall clock")
    mode.add_argument("--offline", action="store_true",
                      help="no CAN: latctld's C cycle in-process, lock-step (driving scenarios)")
    mode.add_argument("--reference", action="store_true",
                      help="no CAN: the float64 reference controller in-process (tuning)")
    r.add_argument("--out", type=Path, help="directory for NAME.json/.csv/.png (default: a temp dir)")
    r.add_argument("--no-plot", action="store_true", help="no PNG (make them with `plot`)")
    r.add_argument("--vehicle", type=Path, help="vehicle file of the controller (tables/sedan.toml)")
    r.add_argument("--plant-vehicle", type=Path,
                   help="vehicle file of the emulated car (default: the controller's)")
    r.add_argument("--table", type=Path, help="gain table (build/tables/sedan.bin)")
    r.add_argument("--latctld", type=Path, help="daemon binary (build/bin/latctld)")
    r.add_argument("--can", default="vcan0", help="CAN interface (vcan0)")
    r.add_argument("--realtime-hz", type=float, default=100.0,
                   help="real-time runs: latctld --rate and the sample rate (100; the TCG VM "
                        "keeps up with about 20)")
    r.add_argument("--noise", action="store_true", help="typical sensor noise on every signal")
    r.add_argument("--delay-ms", type=float,
                   help="emulated EPS transport delay (default: the plant vehicle file's "
                        "actuator_delay)")
    r.add_argument("--lag-ms", type=float, help="EPS time constant (default: actuator_lag)")
    r.add_argument("--rate", type=float, help="EPS rate limit, rad/s (default: max_steer_rate)")
    r.add_argument("--max-angle", type=float, help="EPS angle limit, rad (default: max_steer)")
    r.add_argument("--plant-m", type=float, default=1.0, help="the car's mass × this (1)")
    r.add_argument("--plant-iz", type=float, default=1.0, help="its yaw inertia × this (1)")
    r.add_argument("--plant-extra-delay-ms", type=float, default=0.0,
                   help="its EPS delay this much longer than the file says (0)")
    r.add_argument("--q", type=_floats, help="reference: Q diagonal, 4 numbers")
    r.add_argument("--r", type=float, help="reference: R")
    r.add_argument("--preview", type=float, help="reference: preview_time, s")
    r.add_argument("--max-steer-rate", type=float, help="reference: controller rate limit, rad/s")
    return p


SWEEP_EPILOG = """\
examples:
  latctl-scenario sweep --draws 500 --workers 2 --out build/sweep
        500 random cars (draw i depends on --seed and i only), every scenario nominal and with
        the model mismatch (m, iz +20 %, EPS delay +30 ms); build/sweep/sweep.{json,png}
  latctl-scenario sweep --draws 2000 --dask tcp://scheduler:8786
        on a dask.distributed cluster (each worker needs this checkout, built, at the same path)
exit status: 0 no failed draw, 1 a table refused or a run diverged, 2 usage error
"""


def _sweep(a: argparse.Namespace) -> int:
    unknown = [n for n in a.scenarios if n not in registry.all_scenarios()]
    bad_cases = [c for c in a.cases if c not in sweep.CASES]
    if unknown or bad_cases or a.draws < 1:
        print(f"latctl-scenario sweep: unknown scenario(s)/case(s) {unknown + bad_cases} or "
              f"--draws < 1", file=sys.stderr)
        return 2
    from tqdm import tqdm

    out = a.out.resolve()
    cfg = sweep.SweepConfig(scenarios=a.scenarios, cases=a.cases,
                            base_vehicle=a.vehicle.resolve(), work_dir=out)
    todo = sweep.draws(a.first + a.draws, a.seed)[a.first:]
    results = sweep.execute(todo, cfg, workers=a.workers, dask_address=a.dask,
                            progress=lambda it: tqdm(it, total=len(todo), unit="draw",
                                                     desc="sweep"))
    doc, path = sweep.report(results, cfg, a.seed, out)
    print(sweep.summary_text(doc))
    print(path)
    if not a.no_plot:
        print(sweep.plot(doc, out / "sweep.png"))
    return 1 if doc["summary"]["failed_draws"] else 0


def _list() -> int:
    for sc in registry.all_scenarios().values():
        path = sc.path()
        v_max = max(sc.speed(t / 10.0) for t in range(int(sc.duration_s * 10) + 1))
        kind = "real time" if sc.realtime_only else "lock-step"
        print(f"{sc.name:22s} {kind:9s} peak a_y {path.peak_lateral_accel(v_max):5.2f} m/s2 "
              f"at {v_max:5.2f} m/s  {sc.description}")
    return 0


def _run(a: argparse.Namespace) -> int:
    scs = registry.all_scenarios()
    names = list(scs) if a.all else a.names
    if not names:
        print("latctl-scenario run: name a scenario or give --all", file=sys.stderr)
        return 2
    unknown = [n for n in names if n.removesuffix(REALTIME_SUFFIX) not in scs]
    if unknown:
        print(f"latctl-scenario: unknown scenario(s) {', '.join(unknown)}; see `list`",
              file=sys.stderr)
        return 2
    overrides = {"delay_s": None if a.delay_ms is None else a.delay_ms / 1000.0,
                 "lag_s": None if a.lag_ms is None else a.lag_ms / 1000.0,
                 "max_rate_rad_s": a.rate, "max_angle_rad": a.max_angle}
    opts = runner.RunOptions(can=a.can, noise=a.noise, realtime_hz=a.realtime_hz,
                             actuator_overrides={k: v for k, v in overrides.items()
                                                 if v is not None},
                             mismatch=Mismatch(a.plant_m, a.plant_iz,
                                               a.plant_extra_delay_ms / 1000.0))
    for attr in ("vehicle", "plant_vehicle", "table", "latctld"):
        if getattr(a, attr) is not None:
            setattr(opts, attr, getattr(a, attr).resolve())
    tuning = {"q": a.q, "r": a.r, "preview_time": a.preview, "max_steer_rate": a.max_steer_rate}
    opts.tuning = {k: v for k, v in tuning.items() if v is not None}
    if opts.tuning and not a.reference:
        print("latctl-scenario: --q/--r/--preview/--max-steer-rate need --reference (latctld "
              "and its C cycle read their gains from the table)", file=sys.stderr)
        return 2
    if opts.tuning.get("q") is not None and len(opts.tuning["q"]) != 4:
        print("latctl-scenario: --q needs 4 numbers", file=sys.stderr)
        return 2
    out = a.out or Path(tempfile.mkdtemp(prefix="latctl-scenario-"))
    results = []
    for n in names:
        sc = scs[n.removesuffix(REALTIME_SUFFIX)]
        if a.offline or a.reference:
            if not sc.offline_ok:
                print(f"{n}: skipped offline (it tests latctld's fault handling)")
                continue
            opts.mode = "offline" if a.offline else "reference"
            try:
                res = runner.run_offline(sc, opts)
            except SimError as e:
                print(f"latctl-scenario: {n}: {e}", file=sys.stderr)
                return 2
        else:
            rt = a.realtime or sc.realtime_only or n.endswith(REALTIME_SUFFIX)
            opts.mode = "realtime" if rt else "lockstep"
            for attempt in range(1, REALTIME_ATTEMPTS + 1 if rt else 2):
                print(f"{n}: {opts.mode} ...", flush=True)
                try:
                    res = runner.run_can(sc, opts, out)
                except runner.DaemonError as e:
                    print(f"latctl-scenario: {n}: {e}", file=sys.stderr)
                    return 2
                res.notes["attempts"] = attempt
                late = int(res.notes.get("late_ticks", 0))
                overrun = bool(res.figures.faults_seen & CYCLE_OVERRUN)
                if late <= LATE_TICKS_ALLOWED * res.figures.cycles and not overrun:
                    break
                # the schedule was not kept (a starved machine or VM: samples out late, or
                # latctld's own timer overran): the run says nothing about the control, so
                # it is made again, and the notes keep the count
                print(f"{n}: schedule slipped ({late} of {res.figures.cycles} samples late, "
                      f"CYCLE_OVERRUN {'seen' if overrun else 'not seen'}); again", flush=True)
        files = runner.write_outputs(res, out, plot=not a.no_plot)
        print(f"{n}: {'PASS' if res.passed else 'FAIL'}  peak a_y "
              f"{res.figures.peak_lat_accel_m_s2:.2f} m/s2  "
              + "  ".join(str(p) for p in files.values()), flush=True)
        results.append(files["json"])
    print()
    docs = report.load(results)
    print(report.table(docs))
    return 0 if all(d["passed"] for d in docs) else 1


def _jsons(dirs: list[Path]) -> list[Path]:
    return sorted(p for d in dirs for p in d.glob("*.json"))


def _plot(a: argparse.Namespace) -> int:
    for j in _jsons(a.dirs):
        if json.loads(j.read_text())["figures"]["cycles"]:
            print(runner.plot_outputs(j))
    return 0


def _report(a: argparse.Namespace) -> int:
    docs = report.load(_jsons(a.dirs))
    print(report.table(docs))
    return 0 if docs and all(d["passed"] for d in docs) else 1


def main(argv: list[str] | None = None) -> int:
    a = _parser().parse_args(argv)
    return {"list": lambda _: _list(), "run": _run, "plot": _plot, "report": _report,
            "sweep": _sweep}[a.cmd](a)


if __name__ == "__main__":
    sys.exit(main())
