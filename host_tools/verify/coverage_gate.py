#!/usr/bin/env python3
"""Coverage gate: per-folder line and branch coverage from a gcovr JSON report.

    coverage_gate.py build/coverage/coverage.json --root build/coverage/tree \
        --safety firmware/core firmware/flash/flash_slots.c ... --roots firmware platform/linux \
        [--no-gate]

The thresholds live here and nowhere else:
  safety path (every --safety folder or file): 100 % of lines and >= 95 % of branches, per folder
  every other folder under a --roots folder:   >= 90 % of lines, per folder
A line that cannot be reached carries `GCOVR_EXCL_LINE: <reason>` (or a START/STOP pair with a
reason on the START): an exclusion marker without a reason fails the gate as well.

--floors names a committed file of interim floors, `FOLDER LINES BRANCHES` (percent, `-` for
none), for folders not yet at their gate: such a folder fails below its floor instead of below
the gate, the table shows both, and a floor at or above the gate is stale (fails: delete it).
A floor is a ratchet for work in progress, never a lowered gate: raise it as tests land.

Prints a table per folder, then the uncovered lines of every file that misses its gate (and,
with --all-lines, of every file). Writes the same text to --report. Exit status 1 when a gate
is missed (0 with --no-gate, which only reports), 2 on a usage error.
"""
from __future__ import annotations

import argparse
import json
import re
import sys
from dataclasses import dataclass, field
from pathlib import Path

SAFETY_LINES_PCT = 100.0
SAFETY_BRANCHES_PCT = 95.0
OTHER_LINES_PCT = 90.0

_EXCL = re.compile(r"GCOVR_EXCL_(LINE|START|BR_LINE|BR_START)(.*)$")


@dataclass
class Tally:
    lines: int = 0
    lines_hit: int = 0
    branches: int = 0
    branches_hit: int = 0
    missed: dict[str, list[int]] = field(default_factory=dict)
    missed_branches: dict[str, list[int]] = field(default_factory=dict)

    def line_pct(self) -> float:
        return 100.0 * self.lines_hit / self.lines if self.lines else 100.0

    def branch_pct(self) -> float:
        return 100.0 * self.branches_hit / self.branches if self.branches else 100.0


def ranges(nums: list[int]) -> str:
    out, start, prev = [], None, None
    for n in sorted(set(nums)):
        if start is None:
            start = prev = n
        elif n == prev + 1:
            prev = n
        else:
            out.append(f"{start}" if start == prev else f"{start}-{prev}")
            start = prev = n
    if start is not None:
        out.append(f"{start}" if start == prev else f"{start}-{prev}")
    return ",".join(out)


def group_of(path: str, safety: list[str], roots: list[str]) -> tuple[str, bool] | None:
    """The gate a file counts towards: its safety folder or file, else the folder right under
    its root (ROOT/x/file.c -> ROOT/x; ROOT/file.c -> ROOT), else none."""
    for s in safety:
        if path == s or path.startswith(s.rstrip("/") + "/"):
            return s, True
    for root in roots:
        root = root.rstrip("/")
        if path.startswith(root + "/"):
            below = path[len(root) + 1:].split("/")
            return (f"{root}/{below[0]}" if len(below) > 1 else root), False
    return None


def read_floors(path: Path) -> dict[str, tuple[float | None, float | None]]:
    floors = {}
    for n, raw in enumerate(path.read_text().splitlines(), 1):
        line = raw.split("#", 1)[0].strip()
        if not line:
            continue
        parts = line.split()
        if len(parts) != 3:
            raise SystemExit(f"{path}:{n}: expected FOLDER LINES BRANCHES, got {raw!r}")
        try:
            lines, branches = (None if p == "-" else float(p) for p in parts[1:])
        except ValueError:
            raise SystemExit(f"{path}:{n}: LINES and BRANCHES are percentages or -, got {raw!r}")
        floors[parts[0]] = (lines, branches)
    return floors


def exclusions_without_reason(root: Path, files: list[str]) -> list[str]:
    bad = []
    for f in files:
        try:
            text = (root / f).read_text(errors="replace").splitlines()
        except OSError:
            continue
        for n, line in enumerate(text, 1):
            m = _EXCL.search(line)
            if m and not re.search(r"[:\-—]\s*\w", m.group(2)):
                bad.append(f"{f}:{n}: GCOVR_EXCL_{m.group(1)} without a reason")
    return bad


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0],
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("json", type=Path, help="gcovr --json output")
    ap.add_argument("--root", type=Path, required=True, help="the tree the paths are relative to")
    ap.add_argument("--safety", nargs="+", default=[], help="safety-path folders and files")
    ap.add_argument("--roots", nargs="+", required=True,
                    help="folders whose every folder meets a gate (the 90 %% lines gate unless "
                         "it is on the safety path)")
    ap.add_argument("--exclude", nargs="*", default=[],
                    help="folders or files under --roots that no gate covers (code that only "
                         "runs on the target, under qemu, where gcov cannot count)")
    ap.add_argument("--floors", type=Path, help="interim per-folder floors (see above)")
    ap.add_argument("--no-gate", action="store_true", help="report only, never fail")
    ap.add_argument("--all-lines", action="store_true", help="list uncovered lines of every file")
    ap.add_argument("--report", type=Path)
    args = ap.parse_args()

    floors = read_floors(args.floors) if args.floors else {}
    data = json.loads(args.json.read_text())
    groups: dict[str, Tally] = {}
    is_safety: dict[str, bool] = {}
    files_seen = []
    for f in data["files"]:
        path = f["file"]
        if any(path == e or path.startswith(e.rstrip("/") + "/") for e in args.exclude):
            continue
        g = group_of(path, args.safety, args.roots)
        if g is None:
            continue
        name, safe = g
        files_seen.append(path)
        t = groups.setdefault(name, Tally())
        is_safety[name] = safe
        for ln in f["lines"]:
            if ln.get("gcovr/noncode") or ln.get("gcovr/excluded"):
                continue
            t.lines += 1
            if ln["count"] > 0:
                t.lines_hit += 1
            else:
                t.missed.setdefault(path, []).append(ln["line_number"])
            for br in ln.get("branches", []):
                t.branches += 1
                if br["count"] > 0:
                    t.branches_hit += 1
                else:
                    t.missed_branches.setdefault(path, []).append(ln["line_number"])

    out = []
    failed = [] if groups else [f"(no coverage data for any file under {' '.join(args.roots)})"]
    stale: list[str] = []
    out.append(f"{'folder':<32} {'lines':>16} {'branches':>16}  gate")
    for name in sorted(groups, key=lambda n: (not is_safety[n], n)):
        t = groups[name]
        want_lines, want_branches = ((SAFETY_LINES_PCT, SAFETY_BRANCHES_PCT) if is_safety[name]
                                     else (OTHER_LINES_PCT, None))
        gate = f"lines {want_lines:.0f} %" + (f", branches {want_branches:.0f} % (safety path)"
                                              if want_branches is not None else "")
        if name in floors:
            floor_lines, floor_branches = floors.pop(name)
            if ((floor_lines is None or floor_lines >= want_lines) and
                    (want_branches is None or floor_branches is None or floor_branches >= want_branches)):
                stale.append(name)
            want_lines = floor_lines if floor_lines is not None else want_lines
            want_branches = floor_branches if floor_branches is not None else want_branches
            gate = f"FLOOR lines {want_lines:.1f} %" + (
                f", branches {want_branches:.1f} %" if want_branches is not None else "") + \
                f" (gate: {gate})"
        ok = t.line_pct() >= want_lines and (want_branches is None or t.branch_pct() >= want_branches)
        if not ok:
            failed.append(name)
        out.append(f"{name:<32} {t.line_pct():6.1f} % {t.lines_hit:4d}/{t.lines:<4d} "
                   f"{t.branch_pct():6.1f} % {t.branches_hit:4d}/{t.branches:<4d}  "
                   f"{'ok  ' if ok else 'MISS'} {gate}")
    for name in sorted(groups):
        t = groups[name]
        if name not in failed and not args.all_lines:
            continue
        for path in sorted(set(t.missed) | set(t.missed_branches)):
            out.append(f"  {path}: lines not run {ranges(t.missed.get(path, [])) or '-'}; "
                       f"lines with a branch not taken {ranges(t.missed_branches.get(path, [])) or '-'}")
    bad_excl = exclusions_without_reason(args.root, files_seen)
    out.extend(bad_excl)
    stale += sorted(floors)  # floors of folders that have no coverage data at all
    out.extend(f"{args.floors}: the floor of {name} is stale (at the gate, or no such folder): "
               "delete it" for name in stale)
    verdict = ("coverage gate: " + ("MISSED in " + ", ".join(failed) if failed else "met")
               + (f"; {len(bad_excl)} exclusions without a reason" if bad_excl else "")
               + (f"; {len(stale)} stale floors" if stale else ""))
    out.append(verdict + (" (report only: COVERAGE_GATE=0)" if args.no_gate else ""))
    text = "\n".join(out) + "\n"
    sys.stdout.write(text)
    if args.report:
        args.report.write_text(text)
    if args.no_gate:
        return 0
    return 1 if failed or bad_excl or stale else 0


if __name__ == "__main__":
    sys.exit(main())
