"""Bit-exact replay of a recorded session, and latctld's LCM telemetry of it (issue 6).

One VM boot (replay_session.py) runs the ISO 3888-1 lane change lock-step through the real
latctld with the harness, which records the bus (candump log) and latctld's LCM telemetry
(--lcm into a log file). Then, on the host:
- latctl-replay re-runs the recorded CAN log offline and must reproduce every STEERING_CMD bit
  for bit; a log with one input frame altered must be reported at the right cycle;
- the LCM log, decoded with the PyPI lcm package's generated types, must hold one LATCTL_CYCLE
  per STEERING_CMD, in order, whose fields agree with the frames cantools decodes from the log
  and with latctld's --trace, and LATCTL_TRAJ events for the accepted trajectory.
"""
from __future__ import annotations

import subprocess
from pathlib import Path

import cantools
import lcm
import numpy as np
import pytest

from latctl.lcmtypes.latctl_lcm import cycle_t, traj_event_t

REPO = Path(__file__).resolve().parents[2]
VCAN_RUN = REPO / "build" / "bin" / "vcan-run"
REPLAY = REPO / "build" / "bin" / "latctl-replay"
OUT = REPO / "build" / "hil-replay"
DB = cantools.database.load_file(str(REPO / "dbc" / "latctl.dbc"))
STEERING = DB.get_message_by_name("STEERING_CMD")
CAN_LOG = "iso-dlc-60.can.log"
LCM_LOG = "iso-dlc-60.lcmlog"


@pytest.fixture(scope="module")
def session() -> Path:
    OUT.mkdir(parents=True, exist_ok=True)
    for old in OUT.iterdir():
        if old.is_file():
            old.unlink()
    proc = subprocess.run([str(VCAN_RUN), "--timeout", "900", "--", str(REPO / ".venv/bin/python"),
                           str(REPO / "tests/hil/replay_session.py"), str(OUT)],
                          cwd=REPO, capture_output=True, text=True, timeout=1000)
    (OUT / "vm-run.log").write_text(proc.stdout + proc.stderr)
    assert proc.returncode == 0, proc.stdout[-2000:] + proc.stderr[-2000:]
    return OUT


# the vehicle file latctld ran with: the scenario's profile (iso-dlc-60: the track profile,
# whose envelope differs; the table is sedan.toml's)
VEHICLE = REPO / "tables" / "sedan-track.toml"


def replay(out: Path, log: Path) -> subprocess.CompletedProcess:
    return subprocess.run([str(REPLAY), "--vehicle", str(VEHICLE),
                           "--table", str(REPO / "build/tables/sedan.bin"),
                           "--traj", str(out / "path.csv"), str(log)],
                          capture_output=True, text=True)


def steering_frames(log: Path) -> list[tuple[int, bytes]]:
    """(line number, payload) of every STEERING_CMD in a candump log."""
    frames = []
    for n, line in enumerate(log.read_text().splitlines()):
        parts = line.split()
        if len(parts) >= 3 and parts[2].startswith(f"{STEERING.frame_id:03X}#"):
            frames.append((n, bytes.fromhex(parts[2].split("#")[1])))
    return frames


def test_replay_reproduces_every_steering_frame_bit_for_bit(session):
    r = replay(session, session / CAN_LOG)
    assert r.returncode == 0, r.stderr
    n = len(steering_frames(session / CAN_LOG))
    assert n > 800, "the session is too short to prove anything"
    assert "identical bit for bit" in r.stdout


def test_replay_names_the_first_cycle_that_differs(session, tmp_path):
    lines = (session / CAN_LOG).read_text().splitlines()
    steer = steering_frames(session / CAN_LOG)
    # Alter the yaw-rate frame of a sample in the middle of the run (a valid frame, resealed by
    # nothing: its checksum now fails), so the replayed cycle differs from the recorded one.
    target_line = steer[len(steer) // 2][0]
    yaw_id = f"{DB.get_message_by_name('YAW_RATE').frame_id:03X}#"
    k = max(i for i in range(target_line) if yaw_id in lines[i])
    ts, iface, frame, *flags = lines[k].split()
    data = bytearray.fromhex(frame.split("#")[1])
    data[0] ^= 0x40
    lines[k] = " ".join([ts, iface, f"{frame.split('#')[0]}#{data.hex().upper()}", *flags])
    bad = tmp_path / "bad.log"
    bad.write_text("\n".join(lines) + "\n")
    r = replay(session, bad)
    assert r.returncode == 3, r.stdout + r.stderr
    assert "first mismatch at cycle" in r.stderr


def read_lcm(path: Path) -> tuple[list, list]:
    cycles, events = [], []
    for ev in lcm.EventLog(str(path), "r"):
        if ev.channel == "LATCTL_CYCLE":
            cycles.append(cycle_t.decode(ev.data))
        elif ev.channel == "LATCTL_TRAJ":
            events.append(traj_event_t.decode(ev.data))
    return cycles, events


def test_telemetry_has_one_record_per_cycle_matching_the_bus(session):
    cycles, events = read_lcm(session / LCM_LOG)
    steer = steering_frames(session / CAN_LOG)
    # every cycle sent one STEERING_CMD; the last frame on the bus is the shutdown command
    assert len(cycles) == len(steer) - 1
    assert [c.cycle for c in cycles] == list(range(len(cycles)))
    for c, (_, payload) in zip(cycles, steer):
        sig = STEERING.decode(payload, decode_choices=False)
        assert bool(sig["ACTIVE"]) == c.active
        if c.active:
            assert abs(sig["STEER_ANGLE"] - c.delta_rad) <= 0.5e-4 + 1e-7
        assert c.compute_ns > 0
    active = [c for c in cycles if c.active]
    assert len(active) > 0.8 * len(cycles)
    assert all(c.state == 2 and c.faults == 0 for c in active)
    accepted = [e for e in events if e.kind == traj_event_t.ACCEPTED]
    assert accepted and all(e.count > 100 and e.reason == "" for e in accepted)


def test_telemetry_agrees_with_the_trace(session):
    cycles, _ = read_lcm(session / LCM_LOG)
    trace = session / "iso-dlc-60.trace.csv"
    tr = np.genfromtxt(trace, delimiter=",", names=True)
    assert len(tr) == len(cycles)
    e_d = np.array([c.e[0] for c in cycles])
    ok = np.isfinite(tr["e_d"])
    assert ok.sum() > 0.8 * len(cycles)
    np.testing.assert_array_equal(e_d[ok].astype(np.float32), tr["e_d"][ok].astype(np.float32))
    np.testing.assert_array_equal(np.array([c.delta_ff_rad for c in cycles])[ok].astype(np.float32),
                                  tr["delta_ff"][ok].astype(np.float32))


def test_telemetry_summary_cli_reads_the_log(session):
    out = subprocess.run([str(REPO / ".venv/bin/latctl-telemetry"), "summary",
                          str(session / LCM_LOG)], capture_output=True, text=True)
    assert out.returncode == 0, out.stderr
    cycles, _ = read_lcm(session / LCM_LOG)
    n_active = sum(1 for c in cycles if c.active)
    assert f"{len(cycles)} cycles:" in out.stdout and f"{n_active} ACTIVE" in out.stdout
    assert "fault bits seen: 0x0000" in out.stdout
