"""Shared pieces of the benchmark drivers: markdown tables, the build/bench/ fragments that
`make bench` joins into bench/RESULTS.md, and a description of the machine."""

from __future__ import annotations

import os
import platform
import subprocess
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
FRAGMENTS = ROOT / "build" / "bench"


def table(headers: list[str], rows: list[list[str]]) -> str:
    lines = ["| " + " | ".join(headers) + " |", "|" + "|".join("---" for _ in headers) + "|"]
    lines += ["| " + " | ".join(r) + " |" for r in rows]
    return "\n".join(lines)


def write_fragment(name: str, text: str) -> None:
    """Print `text` and keep it as build/bench/NAME.md for bench/RESULTS.md."""
    FRAGMENTS.mkdir(parents=True, exist_ok=True)
    (FRAGMENTS / f"{name}.md").write_text(text.rstrip() + "\n")
    print(text.rstrip() + "\n")


def machine() -> str:
    cpu = platform.processor() or platform.machine()
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                cpu = line.split(":", 1)[1].strip()
                break
    except OSError:
        pass
    cc = subprocess.run(["cc", "--version"], capture_output=True, text=True).stdout.splitlines()
    return (f"{cpu}, {os.cpu_count()} CPUs, {platform.system()} {platform.release()} "
            f"({platform.machine()}), {cc[0] if cc else 'cc ?'}")


def fmt(v: float, digits: int = 3) -> str:
    """A figure with `digits` significant digits, thousands kept readable."""
    if v == 0:
        return "0"
    if abs(v) >= 1e5 or abs(v) < 1e-3:
        return f"{v:.{digits - 1}e}"
    return f"{v:.{digits}g}" if abs(v) < 10 ** digits else f"{v:,.0f}"
