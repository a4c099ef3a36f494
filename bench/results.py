"""Join the benchmark fragments (build/bench/N-name.md, written by the benchmarks `make bench`
ran just before) into one file with the machine and the date, and print where it went.

usage: results.py OUT.md
"""

from __future__ import annotations

import datetime
import subprocess
import sys
from pathlib import Path

from report import FRAGMENTS, ROOT, machine


def main() -> int:
    out = Path(sys.argv[1])
    parts = sorted(FRAGMENTS.glob("[0-9]-*.md"))
    if not parts:
        print("bench-results: no build/bench/N-*.md: run the benchmarks first", file=sys.stderr)
        return 1
    commit = subprocess.run(["git", "-C", str(ROOT), "describe", "--always", "--dirty"],
                            capture_output=True, text=True).stdout.strip() or "unknown"
    now = datetime.datetime.now(datetime.timezone.utc).strftime("%Y-%m-%d %H:%M UTC")
    head = "\n".join([
        "# latctl benchmarks",
        "",
        "Written by `make bench` (figures, not tests; see mk/90-bench.mk and bench/).",
        "",
        f"- Date: {now}",
        f"- Machine: {machine()}",
        f"- Source: commit {commit}",
    ])
    out.write_text(head + "\n\n" + "\n\n".join(p.read_text().rstrip() for p in parts) + "\n")
    print(f"bench-results: {len(parts)} benchmarks joined into {out}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
