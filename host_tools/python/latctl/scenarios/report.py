"""The figures table, from the NAME.json files a run writes."""
from __future__ import annotations

import json
import math
from pathlib import Path

HEADER = ("scenario", "mode", "max|e_d| m", "RMS e_d m", "max|e_phi| deg", "max|ddelta| rad/s",
          "peak a_y m/s2", "faults", "result")


def _f(v: float | None, fmt: str, scale: float = 1.0) -> str:
    return "-" if v is None or math.isnan(v) else format(v * scale, fmt)


def load(paths: list[Path]) -> list[dict]:
    return [json.loads(p.read_text()) for p in paths]


def table(docs: list[dict]) -> str:
    rows = [HEADER]
    for d in docs:
        f = d["figures"]
        rows.append((d["scenario"], d["mode"], _f(f["max_abs_e_d_m"], ".4f"),
                     _f(f["rms_e_d_m"], ".4f"),
                     _f(f["max_abs_e_phi_rad"], ".3f", 180.0 / math.pi),
                     _f(f["max_steer_rate_rad_s"], ".3f"), _f(f["peak_lat_accel_m_s2"], ".2f"),
                     f"0x{f['faults_seen']:04x}", "PASS" if d["passed"] else "FAIL"))
    widths = [max(len(row[i]) for row in rows) for i in range(len(HEADER))]
    lines = ["  ".join(c.ljust(w) for c, w in zip(row, widths)) for row in rows]
    lines.insert(1, "  ".join("-" * w for w in widths))
    for d in docs:
        lines += [f"  {d['scenario']}: {fail}" for fail in d["failures"]]
    return "\n".join(lines)
