"""The robustness sweep: random vehicles and EPSs, each with its own vehicle file and the table
the product's generator makes from it, driven through latctld's own C cycle in-process
(liblatctl_sim.so, the same frames as on vcan) over a set of scenarios, nominal and with the
car differing from its file (model mismatch).

A draw: m, iz, a, b, |cf|, |cr|, actuator_delay, actuator_lag and max_steer_rate uniform in
RANGES. Its vehicle file is the base file (tables/sedan.toml: its weights and every other
default) with the drawn values; `latctl-table gen` may refuse it (a failed draw, with its
message). Each scenario runs in each case: "nominal" (the car is its file) and "mismatch" (m and
iz +20 %, EPS delay +30 ms). A run diverges when the car leaves its path by more than 5 m or a
signal leaves its DBC range (diverge.py); its figures are kept either way.

Parallel over processes (`workers`, multiprocessing, progress bar) or on a dask.distributed
cluster (`dask_address`). The report: sweep.json (every draw's parameters and figures, the
failures, the worst cases) and sweep.png (worst max|e_d| of each draw over each parameter).
"""
from __future__ import annotations

import json
import math
import multiprocessing
import os
import time
from collections.abc import Callable, Iterable, Iterator
from dataclasses import asdict, dataclass, field
from pathlib import Path

import numpy as np

from ..emulator.c_cycle import SimError
from ..emulator.canio import repo_root
from ..emulator.plant import Mismatch
from . import registry, runner, vehicles

RANGES: dict[str, tuple[float, float]] = {
    "m": (1000.0, 2500.0),                 # kg
    "iz": (1200.0, 4500.0),                # kg·m²
    "a": (1.0, 1.8),                       # m
    "b": (1.0, 1.8),                       # m
    "cf_abs": (60000.0, 200000.0),         # N/rad (cf = −this)
    "cr_abs": (60000.0, 200000.0),
    "actuator_delay": (0.010, 0.080),      # s
    "actuator_lag": (0.050, 0.200),        # s
    "max_steer_rate": (0.3, 0.8),          # rad/s
}
UNITS = {"m": "kg", "iz": "kg m2", "a": "m", "b": "m", "cf_abs": "N/rad", "cr_abs": "N/rad",
         "actuator_delay": "s", "actuator_lag": "s", "max_steer_rate": "rad/s"}
SCENARIOS = ("highway-dlc-100", "highway-dlc-120", "iso-dlc-60", "circle-engage",
             "straight-offset-30")
MISMATCH = Mismatch(m=1.2, iz=1.2, extra_delay_s=0.030)
CASES = {"nominal": Mismatch(), "mismatch": MISMATCH}
BASE_VEHICLE = repo_root() / "tables" / "sedan.toml"
# a scenario beyond a road car's envelope (Scenario.vehicle, the track profile) gets the
# profile's keys set in the drawn car's own file, with the car's own table (the runner's
# scenario_options, vehicles.apply_profile)
# 8 KiB is the default vehicle's flash budget; a drawn car with up to ⌈80 ms / ts⌉ delay states
# has up to 13 gains a row and may need more rows: its table is a file, so the sweep allows 32 KiB
TABLE_MAX_BYTES = 32768
# An oversteering car (understeer gradient K < 0) has a critical speed sqrt(L/−K): at and above
# it the yaw mode of the open-loop car is unstable, and its yaw stiffness falls as 1 − (v/v_crit)²
# (to 36 % at 0.8·v_crit). A divergence at or above this fraction of the plant's critical speed
# (the mismatch case's mass included) is reported in its own class (known limit, see README).
NEAR_CRITICAL = 0.8


def critical_speed_m_s(params: dict[str, float], m_factor: float = 1.0) -> float:
    """sqrt(L/−K) of the linear single-track car with the drawn parameters (mass × m_factor);
    +inf for an understeering or neutral car."""
    L = params["a"] + params["b"]
    k = params["m"] * m_factor / L * (params["b"] / params["cf_abs"]
                                      - params["a"] / params["cr_abs"])
    return math.inf if k >= 0.0 else math.sqrt(L / -k)


@dataclass(frozen=True)
class Draw:
    index: int
    params: dict[str, float]

    def vehicle_values(self) -> dict[str, float | str]:
        p = self.params
        return {"m": p["m"], "iz": p["iz"], "a": p["a"], "b": p["b"], "cf": -p["cf_abs"],
                "cr": -p["cr_abs"], "actuator_delay": p["actuator_delay"],
                "actuator_lag": p["actuator_lag"], "max_steer_rate": p["max_steer_rate"]}


def draws(n: int, seed: int) -> list[Draw]:
    """n draws, reproducible from the seed (the i-th draw does not depend on n)."""
    out = []
    for i in range(n):
        rng = np.random.default_rng([seed, i])
        out.append(Draw(i, {k: float(rng.uniform(lo, hi)) for k, (lo, hi) in RANGES.items()}))
    return out


@dataclass(frozen=True)
class SweepConfig:
    scenarios: tuple[str, ...] = SCENARIOS
    cases: tuple[str, ...] = tuple(CASES)
    base_vehicle: Path = BASE_VEHICLE
    work_dir: Path = field(default_factory=lambda: Path("build") / "sweep")


def _figures(res: runner.RunResult) -> dict[str, object]:
    f = res.figures
    return {"max_abs_e_d_m": f.max_abs_e_d_m, "rms_e_d_m": f.rms_e_d_m,
            "steady_max_abs_e_d_m": None if math.isnan(f.steady_max_abs_e_d_m)
            else f.steady_max_abs_e_d_m,
            "settle_max_abs_e_d_m": f.settle_max_abs_e_d_m,
            "max_steer_rate_rad_s": f.max_steer_rate_rad_s,
            "steering_reversals": f.steering_reversals, "faults_seen": f.faults_seen,
            "diverged": res.notes.get("diverged"), "criteria_failures": res.failures}


def run_draw(draw: Draw, cfg: SweepConfig) -> dict[str, object]:
    """One draw: its vehicle file(s) and table, then every scenario in every case. Never
    raises for what the draw itself does (a refused table, a divergence): those are results."""
    d = cfg.work_dir / "draws" / f"{draw.index:04d}"
    d.mkdir(parents=True, exist_ok=True)
    vf = vehicles.write_variant(cfg.base_vehicle, d / "vehicle.toml", draw.vehicle_values())
    table = d / "table.bin"
    t0 = time.monotonic()
    ok, msg = vehicles.make_table(vf, table, TABLE_MAX_BYTES)
    out: dict[str, object] = {"draw": draw.index, "params": draw.params, "table_ok": ok,
                              "table_message": msg, "gen_s": round(time.monotonic() - t0, 3),
                              "runs": {}}
    if not ok:
        return out
    runs: dict[str, dict[str, object]] = {}
    for case in cfg.cases:
        runs[case] = {}
        for name in cfg.scenarios:
            sc = registry.get(name)
            opts = runner.RunOptions(vehicle=vf, table=table, mode="offline",
                                     mismatch=CASES[case])
            try:
                runs[case][name] = _figures(runner.run_offline(sc, opts))
            except SimError as e:  # the C side refused the file or table
                runs[case][name] = {"error": str(e)}
    out["runs"] = runs
    return out


def _run_draw_star(args: tuple[Draw, SweepConfig]) -> dict[str, object]:
    os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")
    return run_draw(*args)


def execute(todo: list[Draw], cfg: SweepConfig, workers: int = 1,
            dask_address: str | None = None,
            progress: Callable[[Iterable], Iterator] | None = None) -> list[dict[str, object]]:
    """Run the draws: in this process (workers = 1), a process pool, or a dask cluster at
    dask_address ("tcp://host:8786", or a LocalCluster's scheduler address). `progress` wraps
    the iterator of finished draws (e.g. tqdm with total). Results in draw order."""
    wrap = progress or (lambda it: it)
    results: list[dict[str, object]] = []
    if dask_address is not None:
        from distributed import Client, as_completed
        with Client(dask_address) as client:
            futures = client.map(run_draw, todo, cfg=cfg, pure=False)
            results = [f.result() for f in wrap(as_completed(futures))]
    elif workers > 1:
        ctx = multiprocessing.get_context("spawn")  # no fork of a process holding ctypes/BLAS
        with ctx.Pool(workers) as pool:
            results = list(wrap(pool.imap_unordered(_run_draw_star, [(d, cfg) for d in todo])))
    else:
        results = list(wrap(run_draw(d, cfg) for d in todo))
    return sorted(results, key=lambda r: int(r["draw"]))  # type: ignore[arg-type]


def summarise(results: list[dict[str, object]], cfg: SweepConfig) -> dict[str, object]:
    """Failed draws (table refused, a run diverged or errored), and per scenario and case the
    worst max|e_d| with its draw."""
    refused = [r["draw"] for r in results if not r["table_ok"]]
    diverged: list[dict[str, object]] = []
    errors: list[dict[str, object]] = []
    worst: dict[str, dict[str, dict[str, object]]] = {}
    for r in results:
        for case, scs in r["runs"].items():  # type: ignore[union-attr]
            for name, f in scs.items():
                if "error" in f:
                    errors.append({"draw": r["draw"], "case": case, "scenario": name,
                                   "error": f["error"]})
                    continue
                if f["diverged"]:
                    v_crit = critical_speed_m_s(r["params"], CASES[case].m)  # type: ignore[arg-type]
                    v = registry.get(name).speed(0.0)
                    diverged.append({"draw": r["draw"], "case": case, "scenario": name,
                                     "reason": f["diverged"], "critical_speed_m_s": v_crit,
                                     "near_critical": v >= NEAR_CRITICAL * v_crit})
                w = worst.setdefault(name, {}).get(case)
                if w is None or f["max_abs_e_d_m"] > w["max_abs_e_d_m"]:
                    worst[name][case] = {"max_abs_e_d_m": f["max_abs_e_d_m"], "draw": r["draw"],
                                         "diverged": f["diverged"]}
    return {"draws": len(results), "refused_tables": refused, "diverged_runs": diverged,
            "diverged_below_critical": [d for d in diverged if not d["near_critical"]],
            "errors": errors,
            "failed_draws": sorted({*refused, *(d["draw"] for d in diverged),
                                    *(e["draw"] for e in errors)}),
            "worst": worst}


def worst_e_d(r: dict[str, object]) -> float:
    """The draw's largest max|e_d| over every run (inf for a refused table)."""
    vals = [f["max_abs_e_d_m"] for scs in r["runs"].values() for f in scs.values()  # type: ignore[union-attr]
            if "max_abs_e_d_m" in f]
    return max(vals) if vals else math.inf


def plot(doc: dict[str, object], png: Path) -> Path:
    """Worst max|e_d| of each draw (over its scenarios and cases) against each parameter;
    draws with a diverged run in red (at the figure before the stop), refused tables as
    crosses at the top."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    names = list(RANGES)
    fig, axes = plt.subplots(3, 3, figsize=(13, 10), constrained_layout=True)
    results: list[dict[str, object]] = doc["results"]  # type: ignore[assignment]
    ok = [r for r in results if r["table_ok"]]
    bad = [r for r in results if not r["table_ok"]]
    div = {d["draw"] for d in doc["summary"]["diverged_runs"]}  # type: ignore[index]
    y = np.array([worst_e_d(r) for r in ok])
    top = float(np.max(y[np.isfinite(y)])) * 1.5 if len(y) else 1.0
    for ax, k in zip(axes.flat, names):
        x = np.array([r["params"][k] for r in ok])  # type: ignore[index]
        red = np.array([r["draw"] in div for r in ok], dtype=bool)
        ax.scatter(x[~red], y[~red], s=10, c="C0", label="converged")
        if red.any():
            ax.scatter(x[red], y[red], s=18, c="red", label="diverged")
        if bad:
            ax.scatter([r["params"][k] for r in bad], [top] * len(bad), marker="x",  # type: ignore[index]
                       c="k", label="table refused")
        ax.set_yscale("log")
        ax.set_xlabel(f"{k} ({UNITS[k]})")
        ax.set_ylabel("worst max|e_d| (m)")
        ax.grid(True, alpha=0.3)
    axes.flat[0].legend(loc="best", fontsize=8)
    fig.suptitle(f"sweep: {len(results)} draws (seed {doc['seed']}), worst max|e_d| over "
                 f"{', '.join(doc['scenarios'])} ({', '.join(doc['cases'])})")
    fig.savefig(png, dpi=80)
    plt.close(fig)
    return png


def profiles(scenarios: Iterable[str]) -> dict[str, dict[str, object]]:
    """Each scenario's profile: its file and the overlay set in every drawn car's file."""
    out: dict[str, dict[str, object]] = {}
    for name in scenarios:
        prof = registry.get(name).vehicle
        if prof is not None:
            out[name] = {"profile": prof,
                         "overlay": vehicles.profile_overlay(repo_root() / "tables" / prof)}
    return out


def report(results: list[dict[str, object]], cfg: SweepConfig, seed: int,
           out_dir: Path) -> tuple[dict[str, object], Path]:
    """sweep.json in out_dir; returns (its document, its path)."""
    out_dir.mkdir(parents=True, exist_ok=True)
    doc = {"seed": seed, "ranges": RANGES, "scenarios": list(cfg.scenarios),
           "cases": {c: asdict(CASES[c]) for c in cfg.cases},
           "base_vehicle": str(cfg.base_vehicle), "profiles": profiles(cfg.scenarios),
           "summary": summarise(results, cfg),
           "results": results}
    path = out_dir / "sweep.json"
    path.write_text(json.dumps(doc, indent=1) + "\n")
    return doc, path


def summary_text(doc: dict[str, object]) -> str:
    s = doc["summary"]
    lines = [f"{s['draws']} draws: {len(s['refused_tables'])} tables refused, "  # type: ignore[index]
             f"{len(s['diverged_runs'])} runs diverged "  # type: ignore[index]
             f"({len(s['diverged_below_critical'])} below {NEAR_CRITICAL:g}× the car's critical "  # type: ignore[index]
             f"speed), {len(s['errors'])} errors, "  # type: ignore[index]
             f"{len(s['failed_draws'])} failed draws"]  # type: ignore[index]
    lines.append(f"{'scenario':20s} " + "  ".join(f"{c:>22s}" for c in doc["cases"]))  # type: ignore[union-attr]
    for name, cases in s["worst"].items():  # type: ignore[index]
        cells = []
        for c in doc["cases"]:  # type: ignore[union-attr]
            w = cases.get(c)
            cells.append(f"{w['max_abs_e_d_m']:9.4f} m (draw {w['draw']:4d})" if w else "-")
        lines.append(f"{name:20s} " + "  ".join(f"{x:>22s}" for x in cells))
    for d in s["diverged_runs"][:20]:  # type: ignore[index]
        lines.append(f"  draw {d['draw']} {d['case']} {d['scenario']}: {d['reason']} "
                     f"(critical speed {d['critical_speed_m_s']:.1f} m/s)")
    for r in s["refused_tables"][:20]:  # type: ignore[index]
        msg = next(x["table_message"] for x in doc["results"] if x["draw"] == r)  # type: ignore[union-attr]
        lines.append(f"  draw {r}: table refused: {msg}")
    return "\n".join(lines)
