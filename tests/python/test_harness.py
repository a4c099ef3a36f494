"""latctl.harness natively (this kernel may have no CAN): the errors it gives when latctld
cannot run, the command line it builds, the trajectory object it owns. Its runs on vcan are
those of the scenarios, the robustness tests, test_latctld_cli.py's session and bench-e2e."""

from __future__ import annotations

import os
import re
import sys
from pathlib import Path

import numpy as np
import pytest

from latctl.harness import DaemonError, LatctldOnVcan, LatctldProcess, Trajectory, open_bus
from latctl.harness.daemon import LATCTLD, START_LINE, latctld_args
from latctl.traj_shm import TrajShmReader, shm_path

ROOT = Path(__file__).resolve().parents[2]
NO_SUCH_IFACE = "vcan9"   # never brought up, here or in the VM


def test_latctld_exiting_at_start_is_a_daemon_error_with_its_message(tmp_path):
    assert LATCTLD.exists(), "build/bin/latctld is missing: run make"
    with pytest.raises(DaemonError) as e:
        with LatctldOnVcan(NO_SUCH_IFACE, log=tmp_path / "latctld.log"):
            pass
    text = str(e.value)
    assert text.startswith("latctld exited with 3 before start line")
    # the log's tail is in the message: latctld's own words and the command
    assert f"CAN interface '{NO_SUCH_IFACE}' does not exist" in text
    assert f"--can {NO_SUCH_IFACE}" in text


def test_a_process_that_never_prints_the_start_line_times_out_and_is_stopped(tmp_path):
    # a stand-in that neither exits nor prints: the harness must give up, not hang
    p = LatctldProcess(["-c", "import time; time.sleep(60)"], tmp_path / "log",
                       binary=Path(sys.executable))
    with pytest.raises(DaemonError, match=r"no start line within 0.5 s"):
        p.wait_started(0.5)
    rep = p.stop(timeout_s=5.0)
    assert not p.running() and rep.returncode == -15  # SIGTERM ended it


def test_stop_kills_what_ignores_sigterm(tmp_path):
    p = LatctldProcess(["-c", "import signal, time; signal.signal(signal.SIGTERM, "
                        "signal.SIG_IGN); print('up', flush=True); time.sleep(60)"],
                       tmp_path / "log", binary=Path(sys.executable))
    p.wait_for("up", 10.0, "stand-in's line")
    assert p.stop(timeout_s=0.5).returncode == -9
    assert p.stop().returncode == -9  # the same report again


def test_a_missing_binary_is_named(tmp_path):
    with pytest.raises(DaemonError, match="nothing-here is missing: run make"):
        LatctldProcess([], tmp_path / "log", binary=tmp_path / "nothing-here")


def test_the_start_line_pattern_matches_what_latctld_prints():
    # firmware's format string: "latctld %s: %s, table '%s' (%s, %u rows), trajectory %s,
    # %u Hz %s trigger"; a line of its own, whatever comes before or after
    log = ("latctld: realtime: SCHED_FIFO refused (Operation not permitted)\n"
           "latctld 0.3.0: vcan0, table '/x/sedan.bin' (file, 46 rows), trajectory "
           "/latctl_hil_1, 100 Hz frame trigger\nlatctld: stopped\n")
    assert START_LINE.search(log)
    assert not START_LINE.search("latctld 0.3.0: vcan0, table '/x' (file, 46 rows)")
    assert '%u Hz %s trigger\\n"' in (ROOT / "platform" / "linux" / "daemon" / "main.c").read_text()


def test_args_carry_what_was_given_and_nothing_else():
    assert latctld_args("vcan0") == ["--can", "vcan0"]
    args = latctld_args("vcan1", vehicle=Path("/v.toml"), traj="/t", trigger="timer",
                        rate_hz=20.0, engage_hold_ms=200, traj_stale_ms=0, extra=("--no-rt",))
    assert args == ["--can", "vcan1", "--vehicle", "/v.toml", "--traj", "/t", "--trigger",
                    "timer", "--rate", "20", "--engage-hold-ms", "200", "--traj-stale-ms", "0",
                    "--no-rt"]


def test_trajectory_publishes_with_the_writer_and_is_removed_at_close():
    name = f"/latctl_harness_test_{os.getpid()}"
    x = np.arange(0.0, 50.0, 0.5)
    pts = np.column_stack([x, np.full_like(x, 2.0), np.zeros_like(x), np.zeros_like(x)])
    with Trajectory(name, capacity=len(x)) as t:
        assert not os.path.exists(shm_path(name))  # nothing until published
        t.publish(pts)
        with TrajShmReader(name) as r:
            got = r.snapshot().map_points()
        assert np.allclose(got[:, :2], pts[:, :2], atol=1e-3)
    assert not os.path.exists(shm_path(name))


def test_an_absent_interface_is_named():
    with pytest.raises(OSError, match=re.escape(f"'{NO_SUCH_IFACE}' does not exist")):
        open_bus(NO_SUCH_IFACE, [0x200])
