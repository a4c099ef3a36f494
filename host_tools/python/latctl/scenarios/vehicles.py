"""Vehicle files made from another one with some values changed, and their gain tables made by
the product's own generator (build/bin/latctl-table gen): the sweep's random cars, and a
real-time run's table for its own period (a dare-actuator table is valid at its ts only, and
latctld refuses another period); and a scenario's vehicle profile applied to a run's own file.

A profile (e.g. tables/sedan-track.toml, the track profile) is a file of tables/ that differs
from PROFILE_BASE (tables/sedan.toml) only in keys the gain table is not made from: its overlay
is those keys with the profile's values. Applying it to a run writes a copy of the run's vehicle
file with the overlay's keys set, so a drawn car keeps its own chassis, EPS, weights and table
and gets the profile's envelope and engage bounds; for sedan.toml the copy holds exactly
sedan-track.toml's values."""
from __future__ import annotations

import hashlib
import os
import re
import subprocess
import tempfile
import tomllib
from pathlib import Path

from ..emulator.canio import repo_root

TABLE_TOOL = repo_root() / "build" / "bin" / "latctl-table"
PROFILE_BASE = repo_root() / "tables" / "sedan.toml"
# the keys the generator makes the table from (and vehicle_file_matches_table compares, or the
# certificate is judged by): never in a profile's overlay, so the run's table stays valid
TABLE_KEYS = frozenset({"a", "b", "cf", "cr", "m", "iz", "method", "ts", "v_min", "v_max",
                        "grid", "grid_step", "weight_speeds", "q", "r", "actuator_delay",
                        "actuator_lag", "min_delay_margin", "min_stiffness_factor_range"})

Value = float | int | str | list


def _literal(v: Value) -> str:
    if isinstance(v, str):
        return f'"{v}"'
    if isinstance(v, list):
        return "[" + ", ".join(_literal(x) for x in v) + "]"
    return repr(float(v))


def with_values(text: str, values: dict[str, Value]) -> str:
    """The vehicle-file `text` with `key = value` set for each item (an existing line is
    replaced, its comment kept; a missing key is appended). Numbers are written with repr, so
    the file holds exactly the float given."""
    for key, v in values.items():
        lit = _literal(v)
        pat = re.compile(rf"(?m)^(\s*{re.escape(key)}\s*=\s*)([^#\n]*?)(\s*(#.*)?)$")
        if pat.search(text):
            text = pat.sub(lambda m: f"{m.group(1)}{lit}{m.group(3)}", text, count=1)
        else:
            text = text.rstrip("\n") + f"\n{key} = {lit}\n"
    return text


def write_variant(src: Path, dst: Path, values: dict[str, Value]) -> Path:
    dst.parent.mkdir(parents=True, exist_ok=True)
    dst.write_text(with_values(src.read_text(), values))
    return dst


class ProfileError(ValueError):
    """A profile that would change the table (or drops a key of its base file)."""


def profile_overlay(profile: Path, base: Path = PROFILE_BASE) -> dict[str, Value]:
    """The keys whose values in `profile` differ from `base` (both parsed by tomllib), with the
    profile's values. A table key among them, or a base key the profile lacks, is refused."""
    prof = tomllib.loads(profile.read_text())
    ref = tomllib.loads(base.read_text())
    missing = sorted(ref.keys() - prof.keys())
    if missing:
        raise ProfileError(f"{profile.name}: lacks {', '.join(missing)} of {base.name}")
    overlay = {k: v for k, v in prof.items() if ref.get(k) != v}
    table = sorted(TABLE_KEYS & overlay.keys())
    if table:
        raise ProfileError(f"{profile.name}: changes table keys {', '.join(table)} of "
                           f"{base.name} (a profile must run with its base file's table)")
    return overlay


def apply_profile(vehicle_path: Path, profile: Path, out_dir: Path | None = None) -> Path:
    """A copy of `vehicle_path` with `profile`'s overlay set: in out_dir (default a directory
    under the system's temp dir), named by its content, so parallel runs may share it."""
    text = with_values(vehicle_path.read_text(), profile_overlay(profile))
    d = out_dir or Path(tempfile.gettempdir()) / "latctl-profiles"
    d.mkdir(parents=True, exist_ok=True)
    digest = hashlib.sha256(text.encode()).hexdigest()[:16]
    dst = d / f"{vehicle_path.stem}+{profile.stem}-{digest}.toml"
    if not dst.exists():
        tmp = d / f".{dst.name}.{os.getpid()}"
        tmp.write_text(text)
        os.replace(tmp, dst)  # atomic: another process sees the whole file or none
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
