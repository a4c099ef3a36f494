"""Benchmark 1: cost of one control cycle with the gain table vs the same cycle solving the DARE
online (Apollo-style, 150 iterations / 0.01) vs solving it to convergence, at 1, 5, 10, 30 m/s.
Runs build/bin/bench-dare natively (ns, best of 25 short interleaved rounds) and under
valgrind --tool=callgrind (instructions, repeatable), and writes build/bench/1-cycle-cost.md.
With a second vehicle file and table (the lecture's CARE table) their cycle's instructions are
shown beside the default's (the dare-actuator law), so the cost of the actuator-aware cycle is
read against the lecture's δ = −K·e + δ_f.

usage: cycle_cost.py BENCH_DARE_BINARY VEHICLE.toml TABLE.bin [LECTURE.toml LECTURE.bin]
"""

from __future__ import annotations

import json
import re
import subprocess
import sys
import tempfile
from pathlib import Path

from report import fmt, table, write_fragment


def callgrind_counts(binary: str, vehicle: str, table_path: str) -> dict[tuple[str, float], float]:
    """Instructions per cycle for every (variant, speed) block the binary dumps."""
    with tempfile.TemporaryDirectory() as tmp:
        out = Path(tmp) / "cg.out"
        subprocess.run(["valgrind", "--tool=callgrind", "--collect-atstart=no",
                        f"--callgrind-out-file={out}", binary, "count", "--vehicle", vehicle,
                        "--table", table_path], check=True, capture_output=True, text=True)
        counts = {}
        for f in Path(tmp).glob("cg.out*"):
            text = f.read_text()
            label = re.search(r"^desc: Trigger: Client Request: (\S+) (\S+) (\d+)$", text, re.M)
            total = re.search(r"^(?:totals|summary): (\d+)", text, re.M)
            if label and total:
                variant, speed, n = label.group(1), float(label.group(2)), int(label.group(3))
                counts[(variant, speed)] = int(total.group(1)) / n
        return counts


def main() -> int:
    binary, vehicle, table_path = sys.argv[1:4]
    lecture = callgrind_counts(binary, *sys.argv[4:6]) if len(sys.argv) >= 6 else {}
    timing = json.loads(subprocess.run([binary, "time", "--vehicle", vehicle, "--table",
                                        table_path], check=True, capture_output=True,
                                       text=True).stdout)
    ir = callgrind_counts(binary, vehicle, table_path)
    rows_t, rows_i, rows_k = [], [], []
    for r in timing["rows"]:
        v = r["v"]
        rows_t.append([f"{v:g}", fmt(r["table_ns"]), fmt(r["fixed_ns"]), fmt(r["capped_ns"]),
                       fmt(r["converged_ns"]), f"{r['capped_ns'] / r['table_ns']:,.0f}×",
                       f"{r['converged_ns'] / r['table_ns']:,.0f}×"])
        t, q, c, k = (ir.get((name, v), float("nan")) for name in
                      ("table", "fixed", "capped", "converged"))
        rows_i.append([f"{v:g}", fmt(t), fmt(lecture.get(("table", v), float("nan"))),
                       fmt(q), fmt(c), fmt(k), f"{c / t:,.0f}×", f"{k / t:,.0f}×"])
        rows_k.append([f"{v:g}", f"{r['capped_iter']}" + ("" if r["capped_converged"] else
                                                           " (cap hit)"),
                       f"{r['converged_iter']}", f"{100 * r['capped_rel']:.2f} %",
                       fmt(r["capped_steer_rad"]), f"{100 * r['table_rel']:.2f} %"])
    text = "\n\n".join([
        "## 1. Cycle cost: gain table vs online DARE (Apollo-style)",
        "One `lat_cycle_run` along a lane change with the gain read from the table, against the "
        "same cycle preceded by solving the DARE online as Apollo's lateral controller does "
        "(model at vx, Tustin discretisation Ad = (I − A·ts/2)⁻¹(I + A·ts/2), Bd = B·ts, "
        f"Riccati iteration from P = Q, cap {timing['cap_iter']} iterations, tolerance "
        f"{timing['cap_tol']} on max|ΔP|), and against the same solve run to convergence "
        f"(max|ΔP| < {timing['conv_tol']:g}). Q, R, ts from the table header "
        "(tables/sedan.toml). `fixed` is `latq_cycle_run`, the fixed-point core, for comparison.",
        "Time per cycle, ns (best of 25 short interleaved rounds):",
        table(["v (m/s)", "table", "fixed (Q)", "online capped", "online converged",
               "speed-up vs capped", "speed-up vs converged"], rows_t),
        "Instructions per cycle (valgrind --tool=callgrind, repeatable); `table` is the "
        "default table's law (tables/sedan.toml: dare-actuator, the augmented increment with "
        "its steady state, latency preview and actuator estimate), `lecture table` the same "
        "cycle with tables/sedan-lecture.toml's CARE table (δ = −K·e + δ_f):",
        table(["v (m/s)", "table", "lecture table", "fixed (Q)", "online capped",
               "online converged", "ratio capped", "ratio converged"], rows_i),
        "How far the capped online gains are from converged ones (max|ΔK| / max|K|; steering "
        "difference |ΔK·e| for e = [0.5 m, 0.1 m/s, 0.05 rad, 0.01 rad/s]). The last column "
        "compares the table's first four gains with the converged Tustin DARE: with the default "
        "dare-actuator table a different problem (those gains act on the command increment per "
        "cycle, beside the actuator states), so it is context, not an error of either.",
        table(["v (m/s)", "capped iterations", "iterations to converge", "capped vs converged",
               "steering difference (rad)", "table vs converged DARE"], rows_k),
    ])
    write_fragment("1-cycle-cost", text)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
