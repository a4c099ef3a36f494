"""build/bin/vcan-run: what its callers rely on (`make test-vcan`).

Each VM boot costs seconds, so the assertions are grouped into four runs:
  1. the probe (vcan_probe.py) on vcan0+vcan1 with mtdram: streams, status 42, cwd, env,
     can-utils and python-can frames, POSIX shm, multicast on lo, /dev/mtd0 geometry
  2. stdin passed through, default interface set, status 3, and a nested vcan-run in the VM
     (whose kernel has vcan) checks the native path and its --timeout
  3. live output and signal forwarding: SIGTERM reaches the command, which exits 0
  4. --timeout: 124 and a message naming the timeout
On a kernel with CAN, vcan-run runs natively; then run 1's mtdram still needs the VM and the
others check the native path (run 2 then leaves a vcan7 on the host, as native runs do).
"""
import json
import os
import re
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[2]
VCAN_RUN = REPO / "build" / "bin" / "vcan-run"
PROBE = REPO / "tests" / "hil" / "vcan_probe.py"
sys.path.insert(0, str(REPO / "tests" / "hil"))
import vcan_probe  # noqa: E402

BOOT_TIMEOUT = 600  # generous: a loaded 2-core machine boots the VM in up to a minute


def vcan_run(*args, **kwargs) -> subprocess.CompletedProcess:
    return subprocess.run([str(VCAN_RUN), *args], capture_output=True, text=True,
                          timeout=BOOT_TIMEOUT, **kwargs)


@pytest.fixture(scope="module", autouse=True)
def vm_cache():
    """Build the VM cache first: a first use reports its progress on vcan-run's stderr."""
    subprocess.run([sys.executable, str(REPO / "host_tools" / "vm" / "kernel_cache.py")],
                   check=True, capture_output=True, timeout=BOOT_TIMEOUT)


@pytest.fixture(scope="module")
def probe(tmp_path_factory):
    """One boot of the probe, run from a cwd under /tmp with a variable of our own."""
    cwd = tmp_path_factory.mktemp("probe-cwd")
    env = dict(os.environ, VCAN_RUN_TEST_VAR="kept 'quoted' $value\nsecond line")
    run = vcan_run("--ifaces", "vcan0,vcan1", "--mtdram", "1024:64", "--",
                   sys.executable, str(PROBE), str(cwd), cwd=cwd, env=env)
    return run, cwd, env


def test_status_and_streams_are_passed_through(probe):
    run, _, _ = probe
    assert run.returncode == vcan_probe.EXIT_CODE, run.stderr
    assert run.stderr == vcan_probe.STDERR_MARKER + "\n"
    json.loads(run.stdout)  # stdout holds the report and nothing else (no kernel messages)


def report(probe) -> dict:
    run, _, _ = probe
    assert run.returncode == vcan_probe.EXIT_CODE, run.stderr
    return json.loads(run.stdout)


def test_cwd_and_environment_are_kept(probe):
    _, cwd, env = probe
    seen = report(probe)
    assert seen["cwd"] == str(cwd)
    # Documented limit: names a shell cannot export (bash's exported functions) are dropped.
    assert seen["env"] == {k: v for k, v in env.items() if re.fullmatch(r"[A-Za-z_]\w*", k)}


def test_requested_interfaces_exist(probe):
    assert report(probe)["ifaces"] == ["lo", "vcan0", "vcan1"]


def test_cansend_frame_is_seen_by_candump(probe):
    line = report(probe)["candump_vcan1"].split()
    assert line[1:] == ["vcan1", "123#DEADBEEF"]


def test_python_can_socketcan_round_trip(probe):
    assert report(probe)["python_can_vcan0"] == {
        "id": 0x18DAF110, "extended": True, "data": bytes(range(8)).hex(), "channel": "vcan0"}


def test_dev_shm_is_a_tmpfs_shared_between_processes(probe):
    assert report(probe)["shm"] == {"seen": "shm-written", "fstype": ["tmpfs"]}


def test_multicast_stays_on_loopback(probe):
    assert report(probe)["multicast"] == "lcm-on-lo"


def test_mtdram_has_the_requested_geometry(probe):
    assert report(probe)["mtd"] == {"size": 1024 * 1024, "erasesize": 64 * 1024,
                                    "read_back_equal": True}


def up_flag(line: str) -> list:
    """Name and whether UP is among the flags, from a line of `ip -br link show`."""
    words = line.split()
    return [words[0], "UP" in words[-1].strip("<>").split(",")]


def test_stdin_default_interface_native_path_and_status_3():
    """Inside the VM the kernel has vcan, so a nested vcan-run takes the native path."""
    nested = f"{VCAN_RUN} --native"
    script = ('read -r line; echo "got:$line"; ip -br link show vcan0; '
              f'{nested} --ifaces vcan0,vcan7 -- sh -c "ip -br link show vcan7; exit 5"; '
              'echo "native:$?"; '
              f'{nested} --timeout 1 -- sleep 30; echo "native-timeout:$?"; exit 3')
    run = vcan_run("--", "sh", "-c", script, input="hello over stdin\n")
    assert run.returncode == 3, run.stderr
    lines = run.stdout.splitlines()
    assert len(lines) == 5, run.stdout
    assert lines[0] == "got:hello over stdin"
    assert up_flag(lines[1]) == ["vcan0", True]
    assert up_flag(lines[2]) == ["vcan7", True]
    assert lines[3:] == ["native:5", "native-timeout:124"]
    assert run.stderr.startswith("vcan-run: timeout:") and run.stderr.count("\n") == 1


def test_output_is_live_and_sigterm_is_forwarded():
    script = ('trap "echo got-term; exit 0" TERM; echo started; '
              'while :; do sleep 0.1; done')
    proc = subprocess.Popen([str(VCAN_RUN), "--", "sh", "-c", script], stdout=subprocess.PIPE,
                            stderr=subprocess.PIPE, text=True)
    try:
        assert proc.stdout.readline() == "started\n"  # arrives while the command still runs
        proc.send_signal(signal.SIGTERM)
        out, err = proc.communicate(timeout=BOOT_TIMEOUT)
    finally:
        proc.kill()
    assert (proc.returncode, out, err) == (0, "got-term\n", "")


def test_timeout_kills_and_returns_124():
    started = time.monotonic()
    run = vcan_run("--timeout", "3", "--", "sleep", "600")
    assert run.returncode == 124
    assert "timeout" in run.stderr and "3 s" in run.stderr
    assert time.monotonic() - started < 60


def test_output_survives_a_closed_stdin():
    """Started with no standard input at all (fd 0 closed, as a CI runner may), the command's
    stdout and stderr still arrive separately and its status is passed through."""
    run = subprocess.run(f"exec {VCAN_RUN} -- sh -c 'echo out1; echo out2; echo err >&2; exit 4' <&-",
                         shell=True, capture_output=True, text=True, timeout=BOOT_TIMEOUT)
    assert run.returncode == 4, run.stderr
    assert run.stdout == "out1\nout2\n"
    assert run.stderr == "err\n"
