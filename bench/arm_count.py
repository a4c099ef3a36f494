"""Benchmark 5 (embedded): instructions per control cycle of the float and the fixed-point core
on a Cortex-M4F (qemu -M mps2-an386) and a Cortex-M0 (qemu -M microbit, no FPU: the float core
runs on libgcc's soft-float there), counted with qemu's -icount (bench/arm_cycle_count.c);
writes build/bench/5-arm.md.

usage: arm_count.py "QEMU COMMAND..." M4F.elf M0.elf
"""

from __future__ import annotations

import re
import shlex
import subprocess
import sys

from report import table, write_fragment


def count(qemu: str, machine: str, elf: str) -> dict[str, int]:
    out = subprocess.run(shlex.split(qemu) + ["-M", machine, "-kernel", elf], check=True,
                         capture_output=True, text=True, timeout=600).stdout
    return {m.group(1): int(m.group(2))
            for m in re.finditer(r"^(\w+) core: (\d+) instructions per cycle$", out, re.M)}


def main() -> int:
    qemu, m4f, m0 = sys.argv[1:4]
    a, b = count(qemu, "mps2-an386", m4f), count(qemu, "microbit", m0)
    rows = [["Cortex-M4F (FPv4-SP)", f"{a['float']:,}", f"{a['fixed']:,}",
             f"{a['float'] / a['fixed']:.2f}"],
            ["Cortex-M0 (no FPU: float = soft-float)", f"{b['float']:,}", f"{b['fixed']:,}",
             f"{b['float'] / b['fixed']:.2f}"]]
    text = "\n\n".join([
        "## 5. Instructions per cycle on Cortex-M (qemu -icount)",
        "The test vectors' 360 states (tests/arm: drives and independent states, so some "
        "cycles search the whole 261-point trajectory) through `lat_cycle_run` and "
        "`latq_cycle_run`, 4 times each, built with arm-none-eabi-gcc -O2; instructions counted "
        "by qemu-system-arm -icount shift=0 through SysTick, calibrated against a loop of known "
        "length. Instructions, not clock cycles (qemu models no pipeline or wait states).",
        table(["target", "float core", "fixed core", "float / fixed"], rows),
    ])
    write_fragment("5-arm", text)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
