"""Benchmark 6 (MCU images): the whole app on Cortex-M — image sizes and instructions per
control cycle (frame checks, sample assembly, engage/fault logic, core, envelope, the three
encoders), beside the core-only figures of benchmark 5; writes build/bench/6-mcu.md.

The images (platform/cortex-m: mcu-m4f.elf, float core; mcu-m0.elf, ARMv6-M code with the
fixed core, run on the an385's Cortex-M3 for its RAM) replay HIL sessions recorded through
latctld (tests/mcu/record_session.py: REC_DIR/NAME.can.log, .path.csv, manifest.json) under
qemu-system-arm -icount shift=0, counting each sample's app instructions with SysTick (the
semihosting I/O excluded).

usage: mcu_app_cost.py QEMU M4F.elf M0.elf STREAM_TOOL REC_DIR
"""
from __future__ import annotations

import json
import re
import shlex
import subprocess
import sys
import tempfile
from pathlib import Path

from report import FRAGMENTS, table, write_fragment

SIZE_ROWS = (("text", r"^\.(text|rodata|ARM\.exidx)"), ("data", r"^\.data"), ("bss", r"^\.bss"))


def sizes(elf: str) -> dict[str, int]:
    out = subprocess.run(["arm-none-eabi-size", "-A", "-d", elf], check=True, capture_output=True,
                         text=True).stdout
    total = {k: 0 for k, _ in SIZE_ROWS}
    for line in out.splitlines():
        parts = line.split()
        if len(parts) >= 2 and parts[1].isdigit():
            for key, pat in SIZE_ROWS:
                if re.match(pat, parts[0]):
                    total[key] += int(parts[1])
    return total


def flash_region_bytes(elf: str) -> int:
    out = subprocess.run(["arm-none-eabi-nm", "-S", elf], check=True, capture_output=True,
                         text=True).stdout
    m = re.search(r"^\w+ (\w+) R latctl_flash_region$", out, re.M)
    return int(m.group(1), 16) if m else 0


def main() -> int:
    qemu, rec = sys.argv[1], Path(sys.argv[5])
    m4f, m0, stream_tool = (str(Path(a).resolve()) for a in sys.argv[2:5])
    targets = [("Cortex-M4F, float core", "mps2-an386", m4f),
               ("Cortex-M0 code, fixed core", "mps2-an385", m0)]
    manifest = json.loads((rec / "manifest.json").read_text())
    rows = []
    for name, info in manifest.items():
        with tempfile.TemporaryDirectory() as d:
            subprocess.run([stream_tool, "--vehicle", info["vehicle"], "--traj",
                            str(rec / f"{name}.path.csv"), str(rec / f"{name}.can.log"),
                            str(Path(d) / "mcu-in.bin")], check=True)
            for label, board, elf in targets:
                out = subprocess.run(shlex.split(qemu) + ["-M", board, "-kernel", elf], cwd=d,
                                     check=True, capture_output=True, text=True,
                                     timeout=600).stdout
                m = re.search(r"(\d+) cycles\n.*mean (\d+), max (\d+), first (\d+)", out)
                rows.append([name, label, m.group(1)] +
                            [f"{int(m.group(k)):,}" for k in (2, 3, 4)])
    size_rows = []
    for label, _, elf in targets:
        s = sizes(elf)
        size_rows.append([label, f"{s['text']:,}", f"{s['data']:,}", f"{s['bss']:,}",
                          f"{flash_region_bytes(elf):,}"])
    core = (FRAGMENTS / "5-arm.md")
    core_lines = [l for l in core.read_text().splitlines() if l.startswith("| Cortex")] \
        if core.exists() else []
    text = "\n\n".join([
        "## 6. The whole app on a Cortex-M4F (qemu -icount)",
        "build/mcu/mcu-m4f.elf and mcu-m0.elf (platform/cortex-m: latctld's app, CAN layer, "
        "envelope, vehicle-file parser and A/B slot code; the float core on the M4F, the fixed "
        "core in ARMv6-M code — soft-float for the app's float parts — run on qemu's mps2-an385 "
        "for its RAM; newlib-nano, arm-none-eabi-gcc -O2) replaying HIL sessions recorded "
        "through latctld; per sample the instructions of its input frames' checks and the cycle "
        "(core, envelope, the three encoders), semihosting I/O excluded. The fixed core's first "
        "sample converts the table and the trajectory to Q.",
        table(["image", ".text (+ .rodata)", ".data", ".bss",
               "of which the table flash region (2 slots)"], size_rows),
        ".bss is the replay's static buffers (trajectory up to 4096 points, a table copy, the "
        "vehicle-file text, the fixed core's Q trajectory and gains), not the app's state "
        "(cycle_t: under 1 KiB with the float core).",
        table(["session", "image", "cycles", "app instructions / cycle (mean)",
               "max (after the first)", "first sample"], rows),
        "Core only (benchmark 5, the test vectors): " +
        ("; ".join(f"{l.split('|')[1].strip()}: float core {l.split('|')[2].strip()}, fixed "
                   f"core {l.split('|')[3].strip()}" for l in core_lines) if core_lines
         else "run `make bench-arm`") + " instructions per cycle.",
    ])
    write_fragment("6-mcu", text)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
