"""Vehicle files made from another one with some values changed, and their gain tables made by
the product's own generator (build/bin/latctl-table gen): the sweep's random cars, and a
real-time run's table for its own period (a dare-actuator table is valid at its ts only, and
latctld refuses another period)."""
from __future__ import annotations

import re
import subprocess
from pathlib import Path

from ..emulator.canio import repo_root

TABLE_TOOL = repo_root() / "build" / "bin" / "latctl-table"


def with_values(text: str, values: dict[str, float | str]) -> str:
    """The vehicle-file `text` with `key = value` set for each item (an existing line is
    replaced, its comment kept; a missing key is appended). Numbers are written with repr, so
    the file holds exactly the float given."""
    for key, v in values.items():
        lit = f'"{v}"' if isinstance(v, str) else repr(float(v))
        pat = re.compile(rf"(?m)^(\s*{re.escape(key)}\s*=\s*)([^#\n]*?)(\s*(#.*)?)$")
        if pat.search(text):
            text = pat.sub(lambda m: f"{m.group(1)}{lit}{m.group(3)}", text, count=1)
        else:
            text = text.rstrip("\n") + f"\n{key} = {lit}\n"
    return text


def write_variant(src: Path, dst: Path, values: dict[str, float | str]) -> Path:
    dst.parent.mkdir(parents=True, exist_ok=True)
    dst.write_text(with_values(src.read_text(), values))
    return dst


def make_table(vehicle_path: Path, out: Path, max_bytes: int | None = None,
               tool: Path = TABLE_TOOL) -> tuple[bool, str]:
    """Run `latctl-table gen VEHICLE -o OUT [--max-bytes N]`: (True, its warnings) or (False,
    why it refused)."""
    extra = [] if max_bytes is None else ["--max-bytes", str(max_bytes)]
    proc = subprocess.run([str(tool), "gen", str(vehicle_path), "-o", str(out), *extra],
                          capture_output=True, text=True)
    msg = (proc.stderr.strip() or proc.stdout.strip()).replace(f"{vehicle_path}", "VEHICLE")
    if proc.returncode != 0:
        return False, msg.splitlines()[-1] if msg else f"exit status {proc.returncode}"
    return True, "; ".join(line for line in msg.splitlines() if "warn" in line.lower())
