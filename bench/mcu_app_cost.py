"""Benchmark 6 (MCU image): the whole app on the Cortex-M4F — image sizes and instructions per
control cycle (frame checks, sample assembly, engage/fault logic, core, envelope, the three
encoders), beside the core-only figures of benchmark 5; writes build/bench/6-mcu.md.

The image (platform/cortex-m, build/mcu/mcu-m4f.elf) replays HIL sessions recorded through
latctld (tests/mcu/record_session.py: REC_DIR/NAME.can.log, .path.csv, manifest.json) under
qemu-system-arm -M mps2-an386 -icount shift=0, counting each sample's app instructions with
SysTick (the semihosting I/O excluded).

usage: mcu_app_cost.py QEMU M4F.elf STREAM_TOOL REC_DIR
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
    qemu, rec = sys.argv[1], Path(sys.argv[4])
    elf, stream_tool = str(Path(sys.argv[2]).resolve()), str(Path(sys.argv[3]).resolve())
    manifest = json.loads((rec / "manifest.json").read_text())
    rows = []
    for name, info in manifest.items():
        with tempfile.TemporaryDirectory() as d:
            subprocess.run([stream_tool, "--vehicle", info["vehicle"], "--traj",
                            str(rec / f"{name}.path.csv"), str(rec / f"{name}.can.log"),
                            str(Path(d) / "mcu-in.bin")], check=True)
            out = subprocess.run(shlex.split(qemu) + ["-M", "mps2-an386", "-kernel", elf], cwd=d,
                                 check=True, capture_output=True, text=True, timeout=600).stdout
        m = re.search(r"(\d+) cycles\n.*mean (\d+), max (\d+)", out)
        rows.append([name, m.group(1), f"{int(m.group(2)):,}", f"{int(m.group(3)):,}"])
    s = sizes(elf)
    region = flash_region_bytes(elf)
    core = (FRAGMENTS / "5-arm.md")
    core_line = next((l for l in core.read_text().splitlines() if "Cortex-M4F" in l), None) \
        if core.exists() else None
    text = "\n\n".join([
        "## 6. The whole app on a Cortex-M4F (qemu -icount)",
        "build/mcu/mcu-m4f.elf (platform/cortex-m: latctld's app, CAN layer, envelope, vehicle-file "
        "parser and A/B slot code, float core, newlib-nano, arm-none-eabi-gcc -O2) replaying HIL "
        "sessions recorded through latctld; per sample the instructions of its input frames' "
        "checks and the cycle (core, envelope, the three encoders), semihosting I/O excluded.",
        table(["image", ".text (+ .rodata)", ".data", ".bss", "of which table flash region"],
              [["Cortex-M4F app image", f"{s['text']:,}", f"{s['data']:,}", f"{s['bss']:,}",
                f"{region:,} (in .text: a 2-slot image)"]]),
        table(["session", "cycles", "app instructions / cycle (mean)", "max"], rows),
        "Core only (benchmark 5, lat_cycle_run on the test vectors, Cortex-M4F): " +
        (f"float core {core_line.split('|')[2].strip()}, fixed core "
         f"{core_line.split('|')[3].strip()} instructions per cycle" if core_line
         else "run `make bench-arm`") + ".",
    ])
    write_fragment("6-mcu", text)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
