"""latctld's start-up errors past the CAN socket, which only a kernel with CAN reaches (this
host has none: tests/python/test_latctld_cli.py stops at the interface there). One
`build/bin/vcan-run` runs latctld once per case with a shell script (no Python inside the VM:
importing costs a minute under emulation) and leaves each exit status and stderr in a folder;
each case's expected line is written out here from cli.h's exit codes and the README.

Exit codes (platform/linux/daemon/cli.h): 2 vehicle file / gain table, 3 system/CAN.
"""

from __future__ import annotations

import shlex
import subprocess
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
LATCTLD = ROOT / "build" / "bin" / "latctld"
VCAN_RUN = ROOT / "build" / "bin" / "vcan-run"

# name: (latctld options, exit status, a line its stderr must hold)
CASES = {
    "down": (["--can", "vcan1"], 3,
             "latctld: CAN interface 'vcan1' is down (ip link set vcan1 up type can bitrate 500000)"),
    "not_can": (["--can", "lo"], 3,
                "latctld: CAN interface 'lo': not a CAN interface: Protocol wrong type for socket"),
    "lcm": (["--can", "vcan0", "--lcm", "nosuch://provider"], 3,
            "latctld: telemetry: LCM could not open provider 'nosuch://provider'"),
    "trace": (["--can", "vcan0", "--trace", "/nonexistent-dir/t.csv"], 3,
              "latctld: trace '/nonexistent-dir/t.csv': No such file or directory"),
}
# started, stopped with SIGTERM: the trace's writes fail (/dev/full), so its end is a warning
FULL_TRACE = ["--can", "vcan0", "--trigger", "frame", "--no-rt", "--trace", "/dev/full"]


def script(out: Path) -> str:
    d = shlex.quote(str(out))
    bin_ = shlex.quote(str(LATCTLD))
    lines = ["set -u", "ip link set vcan1 down"]
    for name, (args, _, _) in CASES.items():
        lines.append(f"timeout 60 {bin_} {' '.join(map(shlex.quote, args))} --no-rt "
                     f"2> {d}/{name}.err; echo $? > {d}/{name}.rc")
    lines += [
        f"{bin_} {' '.join(FULL_TRACE)} 2> {d}/full.err & pid=$!",
        # SIGTERM only once latctld says it runs (signals blocked, the loop reading them)
        f"for i in $(seq 600); do grep -q 'trigger$' {d}/full.err && break; sleep 0.1; done",
        "kill -TERM $pid; wait $pid; echo $? > " + f"{d}/full.rc",
    ]
    return "\n".join(lines) + "\n"


@pytest.fixture(scope="module")
def results(tmp_path_factory) -> dict[str, tuple[int, str]]:
    assert VCAN_RUN.exists(), "build/bin/vcan-run is missing: run make"
    out = tmp_path_factory.mktemp("startup")
    (out / "run.sh").write_text(script(out))
    r = subprocess.run([str(VCAN_RUN), "--timeout", "400", "--ifaces", "vcan0,vcan1", "--",
                        "sh", str(out / "run.sh")],
                       capture_output=True, text=True, timeout=500, cwd=ROOT)
    assert r.returncode == 0, r.stdout + r.stderr
    return {name: (int((out / f"{name}.rc").read_text()), (out / f"{name}.err").read_text())
            for name in [*CASES, "full"]}


@pytest.mark.parametrize("name", list(CASES))
def test_startup_error_past_the_can_socket(results, name):
    _, status, line = CASES[name]
    rc, err = results[name]
    assert rc == status, err
    # latctld's one line (LCM may print its own complaint besides)
    assert [ln for ln in err.splitlines() if ln.startswith("latctld:")] == [line], err


def test_a_trace_that_cannot_be_written_is_a_warning_at_exit(results):
    rc, err = results["full"]
    assert rc == 0, err
    assert "latctld: warning: trace '/dev/full' incomplete" in err.splitlines()
