"""Talk to build/tests/codec_cli (tests/unit/can/codec_cli.c): the C CAN layer on stdin/stdout.

Shared by test_dbc_codec.py and test_crc.py; `make` builds the program.
"""

from __future__ import annotations

import os
import subprocess
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
# LATCTL_CODEC_CLI runs the same tests against another build of the program (make mutation).
CLI = Path(os.environ.get("LATCTL_CODEC_CLI", ROOT / "build" / "tests" / "codec_cli"))
DBC = ROOT / "dbc" / "latctl.dbc"


def run(lines: list[str]) -> list[dict[str, str]]:
    """Send the command lines in one process; one dict (key=value fields) per answer."""
    assert CLI.exists(), f"{CLI} is missing: run `make` first"
    proc = subprocess.run([str(CLI)], input="\n".join(lines) + "\n", capture_output=True,
                          text=True, check=True, timeout=60)
    answers = [dict(field.split("=", 1) for field in line.split())
               for line in proc.stdout.splitlines()]
    assert len(answers) == len(lines), proc.stdout
    return answers
