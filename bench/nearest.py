"""Benchmark 2: nearest-point search per cycle vs trajectory length, windowed vs full, for the
float and the fixed-point core, and the whole cycle in steady state vs searching fully; writes
build/bench/2-nearest.md.

usage: nearest.py BENCH_NEAREST_BINARY VEHICLE.toml TABLE.bin
"""

from __future__ import annotations

import json
import subprocess
import sys

from report import fmt, table, write_fragment


def main() -> int:
    binary, vehicle, table_path = sys.argv[1:4]
    data = json.loads(subprocess.run([binary, "--vehicle", vehicle, "--table", table_path],
                                     check=True, capture_output=True, text=True).stdout)
    rows = []
    for r in data["rows"]:
        rows.append([f"{r['points']:,}", fmt(r["float_window_ns"]), fmt(r["float_full_ns"]),
                     f"{r['float_full_ns'] / r['float_window_ns']:,.0f}×",
                     fmt(r["fixed_window_ns"]), fmt(r["fixed_full_ns"]),
                     fmt(r["cycle_window_ns"]), fmt(r["cycle_full_ns"]),
                     f"{r['float_window_fallbacks']} / {r['cycle_window_fallbacks']} of "
                     f"{r['cycles']:,}"])
    text = "\n\n".join([
        "## 2. Nearest-point search vs trajectory length",
        "Per cycle, ns (best of 7 rounds), a lane-change trajectory with points 0.1 m apart, "
        "the vehicle 0.3 m off it at 10 m/s, 100 Hz. *Windowed* is the search the cycle runs in "
        f"steady state (±{data['half_window']} points around the last match, trusted only when "
        "the minimum is inside the window); *full* scans every point (what a new trajectory or "
        "an untrusted window costs). *Cycle* is the whole `lat_cycle_run`: steady state vs a new "
        "trajectory id every cycle (so every cycle searches fully). Fallbacks: windowed searches "
        "that went full (the first cycle always does; the cycle's last few, whose predicted "
        "position — the vehicle file's preview time — lies beyond the last point, do too: a "
        "window is never trusted on a path end).",
        table(["points", "float windowed", "float full", "full / windowed", "fixed windowed",
               "fixed full", "cycle steady", "cycle full search", "fallbacks (search / cycle)"],
              rows),
    ])
    write_fragment("2-nearest", text)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
