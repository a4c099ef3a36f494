"""coverage_gate.py's folders: every folder right under each --roots folder has its own gate.

A synthetic gcovr JSON report (the shape `gcovr --json` writes: files, lines, counts), its
percentages counted by hand, run through the script as make's coverage-gate runs it."""
from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

REPO = Path(__file__).resolve().parents[2]
GATE = REPO / "host_tools" / "verify" / "coverage_gate.py"


def lines(hit: int, missed: int) -> list[dict]:
    """`hit` run lines, then `missed` lines never run (no branches)."""
    return [{"line_number": n + 1, "count": 1 if n < hit else 0, "branches": []}
            for n in range(hit + missed)]


def run_gate(tmp_path: Path, files: dict[str, list[dict]], *extra: str):
    report = tmp_path / "coverage.json"
    report.write_text(json.dumps({"files": [{"file": f, "lines": ls} for f, ls in files.items()]}))
    for f in files:  # the exclusion-marker check reads the sources
        (tmp_path / f).parent.mkdir(parents=True, exist_ok=True)
        (tmp_path / f).write_text("int x;\n")
    return subprocess.run([sys.executable, str(GATE), str(report), "--root", str(tmp_path),
                           "--safety", "firmware/core", "--roots", "firmware", "platform/linux",
                           *extra], capture_output=True, text=True)


def row(out: str, folder: str) -> str:
    hits = [ln for ln in out.splitlines() if ln.split(" ")[0] == folder]
    assert len(hits) == 1, f"no single row for {folder} in:\n{out}"
    return hits[0]


def test_platform_folders_are_gated_each_on_its_own(tmp_path):
    r = run_gate(tmp_path, {
        "firmware/core/a.c": lines(10, 0),             # safety: 100 %
        "firmware/config/b.c": lines(9, 1),            # 90 %: met
        "platform/linux/daemon/c.c": lines(17, 3),     # 85 %: missed
        "platform/linux/daemon/d.c": lines(20, 0),     # same folder: 37/40 = 92.5 %, met
        "platform/linux/shm/e.c": lines(8, 2),         # 80 %: missed
        "platform/cortex-m/f.c": lines(0, 10),         # under no root: no gate
    })
    assert row(r.stdout, "platform/linux/daemon").split()[1:3] == ["92.5", "%"]
    assert "ok" in row(r.stdout, "platform/linux/daemon")
    assert "MISS" in row(r.stdout, "platform/linux/shm")
    assert "ok" in row(r.stdout, "firmware/config")
    assert "platform/cortex-m" not in r.stdout
    assert "MISSED in platform/linux/shm" in r.stdout
    assert r.returncode == 1


def test_a_file_directly_under_a_root_counts_for_the_root(tmp_path):
    r = run_gate(tmp_path, {"platform/linux/g.c": lines(1, 1), "firmware/core/a.c": lines(4, 0)})
    assert "MISS" in row(r.stdout, "platform/linux")
    assert r.returncode == 1


def test_all_gates_met_exits_zero(tmp_path):
    r = run_gate(tmp_path, {"firmware/core/a.c": lines(4, 0),
                            "platform/linux/telemetry/t.c": lines(9, 0)})
    assert "coverage gate: met" in r.stdout
    assert r.returncode == 0, r.stdout + r.stderr


def floors(tmp_path: Path, text: str) -> str:
    f = tmp_path / "floors.txt"
    f.write_text(text)
    return str(f)


def test_a_floor_holds_a_folder_below_its_gate_and_still_fails_below_the_floor(tmp_path):
    files = {"firmware/core/a.c": lines(97, 3),          # safety: 97 % < 100 %
             "platform/linux/daemon/c.c": lines(85, 15)}  # 85 % < 90 %
    ok = run_gate(tmp_path, files, "--floors",
                  floors(tmp_path, "# interim\nfirmware/core 96.5 -\nplatform/linux/daemon 85 -\n"))
    assert "FLOOR lines 96.5 %" in row(ok.stdout, "firmware/core")
    assert "gate: lines 100 %" in row(ok.stdout, "firmware/core")
    assert ok.returncode == 0, ok.stdout
    low = run_gate(tmp_path, files, "--floors", floors(tmp_path, "firmware/core 98 -\n"))
    assert "MISS" in row(low.stdout, "firmware/core")
    assert "MISSED in firmware/core, platform/linux/daemon" in low.stdout  # no floor: the gate
    assert low.returncode == 1


def test_a_floor_at_the_gate_or_for_no_folder_is_stale(tmp_path):
    files = {"firmware/core/a.c": lines(10, 0)}
    at_gate = run_gate(tmp_path, files, "--floors", floors(tmp_path, "firmware/core 100 95\n"))
    assert "the floor of firmware/core is stale" in at_gate.stdout
    assert at_gate.returncode == 1
    unknown = run_gate(tmp_path, files, "--floors", floors(tmp_path, "firmware/gone 50 -\n"))
    assert "the floor of firmware/gone is stale" in unknown.stdout
    assert unknown.returncode == 1


def test_a_malformed_floor_line_is_named(tmp_path):
    r = run_gate(tmp_path, {"firmware/core/a.c": lines(10, 0)}, "--floors",
                 floors(tmp_path, "firmware/core ninety -\n"))
    assert "floors.txt:1" in r.stderr and "percentages" in r.stderr
    assert r.returncode != 0
