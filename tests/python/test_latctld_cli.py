"""latctld's command line and start-up errors (natively: this kernel may have no CAN at all),
and one session on real vcan inside `build/bin/vcan-run`: frames in packed by cantools from
the DBC, frames out decoded by cantools, CRC-8 checked with crccheck (not the project's code).

Exit codes (platform/linux/daemon/cli.h): 1 usage, 2 vehicle file / gain table / config, 3 system/CAN.
"""

from __future__ import annotations

import json
import re
import shutil
import subprocess
from pathlib import Path

import cantools
import numpy as np
import pytest
from crccheck.crc import Crc8SaeJ1850

from latctl.traj_shm import TrajShmWriter, shm_path, unlink

ROOT = Path(__file__).resolve().parents[2]
LATCTLD = ROOT / "build" / "bin" / "latctld"
VCAN_RUN = ROOT / "build" / "bin" / "vcan-run"
SESSION = Path(__file__).with_name("latctld_vcan_session.py")
VEHICLE = ROOT / "tables" / "sedan.toml"
TABLE = ROOT / "tables" / "sedan.bin"
DB = cantools.database.load_file(str(ROOT / "dbc" / "latctl.dbc"))

FAULT_BITS = {str(name): value for value, name in
              DB.get_message_by_name("LATCTL_STATUS").get_signal_by_name("FAULTS").choices.items()}
STATE = {str(name): value for value, name in
         DB.get_message_by_name("LATCTL_STATUS").get_signal_by_name("STATE").choices.items()}


def latctld(*args: str, timeout: float = 10.0) -> subprocess.CompletedProcess:
    return subprocess.run([str(LATCTLD), *args], capture_output=True, text=True, timeout=timeout,
                          cwd=ROOT)


def one_line(stderr: str) -> str:
    lines = stderr.strip().splitlines()
    assert len(lines) == 1, f"expected one line on stderr, got: {stderr!r}"
    return lines[0]


def vehicle_variant(tmp_path: Path, **changes: str) -> Path:
    """A copy of the default vehicle file with some `key = value` lines replaced."""
    text = VEHICLE.read_text()
    for key, value in changes.items():
        text, n = re.subn(rf"^{key}\s*=.*$", f"{key} = {value}", text, flags=re.M)
        assert n == 1, key
    out = tmp_path / "vehicle.toml"
    out.write_text(text)
    return out


# ---------------------------------------------------------------------------- command line

def test_help_shows_options_examples_and_exit_codes():
    r = latctld("--help")
    assert r.returncode == 0 and r.stderr == ""
    for word in ("--can IFACE", "--vehicle", "--table", "--traj", "--rate", "--trigger",
                 "--trace", "examples:", "latctld --can vcan0", "exit status"):
        assert word in r.stdout, word


def test_version():
    r = latctld("--version")
    assert r.returncode == 0
    assert re.fullmatch(r"latctld \d+\.\d+\.\d+\n", r.stdout)


@pytest.mark.parametrize("args, message", [
    (["--bogus"], "unknown option '--bogus'"),
    (["--rate", "0"], "--rate: '0' is not an integer 1..1000 Hz"),
    (["--rate", "100x"], "--rate: '100x' is not an integer 1..1000 Hz"),
    (["--trigger", "sometimes"], "--trigger: 'sometimes' is neither timer nor frame"),
    (["--traj", "a/b"], "--traj: bad shm name 'a/b'"),
    (["--traj", "/"], "--traj: bad shm name '/'"),
    (["--rate"], "option '--rate' needs an argument"),
    (["stray"], "unexpected argument 'stray'"),
])
def test_bad_usage_exits_1_with_message_and_usage(args, message):
    r = latctld(*args)
    assert r.returncode == 1
    first, *rest = r.stderr.splitlines()
    assert first.startswith("latctld: ") and message in first
    assert rest and rest[0].startswith("usage: latctld")


# ---------------------------------------------------------------------- start-up errors

def test_missing_vehicle_file(tmp_path):
    r = latctld("--vehicle", str(tmp_path / "none.toml"))
    assert r.returncode == 2
    assert "none.toml" in one_line(r.stderr) and "No such file" in r.stderr


def test_bad_vehicle_file_names_key(tmp_path):
    r = latctld("--vehicle", str(vehicle_variant(tmp_path, cf="110000")))
    assert r.returncode == 2
    line = one_line(r.stderr)
    assert "'cf'" in line and "< 0" in line


def test_missing_table(tmp_path):
    r = latctld("--table", str(tmp_path / "none.bin"))
    assert r.returncode == 2
    line = one_line(r.stderr)
    assert line.startswith("latctld: table: ") and "none.bin" in line
    assert "No such file" in line


def test_corrupt_table_fails_its_crc(tmp_path):
    data = bytearray(TABLE.read_bytes())
    data[len(data) // 2] ^= 0x01  # a gain byte: header fine, CRC wrong
    bad = tmp_path / "corrupt.bin"
    bad.write_bytes(bytes(data))
    r = latctld("--table", str(bad))
    assert r.returncode == 2
    line = one_line(r.stderr)
    assert "corrupt.bin" in line and "CRC" in line.upper()


def vehicle_value(key: str) -> float:
    """A number of the default vehicle file (what the committed table was solved for)."""
    m = re.search(rf"^{key}\s*=\s*([-+0-9.eE]+)", VEHICLE.read_text(), flags=re.M)
    assert m, key
    return float(m.group(1))


def test_table_for_other_weights_is_refused(tmp_path):
    # r is a schedule over weight_speeds: every entry doubled
    m = re.search(r"^r\s*=\s*\[([^\]]*)\]", VEHICLE.read_text(), flags=re.M)
    assert m, "r"
    r_table = [float(v) for v in m.group(1).split(",")]
    doubled = "[" + ", ".join(f"{2 * v:g}" for v in r_table) + "]"
    r = latctld("--vehicle", str(vehicle_variant(tmp_path, r=doubled)))
    assert r.returncode == 2
    line = one_line(r.stderr)
    assert "solved for another vehicle or Q/R" in line
    assert re.search(r"\br\[\d\]: table [0-9.]+, vehicle file [0-9.]+", line), line


def test_table_for_other_vehicle_is_refused(tmp_path):
    m_table = vehicle_value("m")
    r = latctld("--vehicle", str(vehicle_variant(tmp_path, m=f"{m_table + 88:g}")))
    assert r.returncode == 2
    assert f"m: table {m_table:g}, vehicle file {m_table + 88:g}" in one_line(r.stderr)


def test_dare_gains_need_their_rate(tmp_path):
    ts = vehicle_value("ts")
    rate = int(round(2.0 / ts))  # twice the rate the gains were solved for
    r = latctld("--vehicle", str(vehicle_variant(tmp_path, method='"dare"')), "--rate", str(rate))
    assert r.returncode == 2
    line = one_line(r.stderr)
    assert "DARE" in line and f"ts = {ts:g} s" in line and f"--rate {rate} Hz" in line


def test_dare_actuator_gains_need_their_rate(tmp_path):
    """The default table (dare-actuator) runs only at its own period: one line, exit 2."""
    ts = vehicle_value("ts")
    rate = int(round(0.5 / ts))
    r = latctld("--rate", str(rate))
    assert r.returncode == 2
    line = one_line(r.stderr)
    assert "dare-actuator" in line and f"ts = {ts:g} s" in line and f"--rate {rate} Hz" in line


def test_steer_limit_beyond_the_dbc_is_refused(tmp_path):
    r = latctld("--vehicle", str(vehicle_variant(tmp_path, max_steer="0.9")))
    assert r.returncode == 2
    assert "max_steer" in one_line(r.stderr) and "DBC" in r.stderr


def test_no_such_interface():
    r = latctld("--can", "vcan9")
    assert r.returncode == 3
    assert one_line(r.stderr) == "latctld: CAN interface 'vcan9' does not exist (No such device)"


def test_interface_that_is_not_can():
    # natively this kernel has no PF_CAN; with CAN support `lo` is simply not a CAN interface
    r = latctld("--can", "lo")
    assert r.returncode == 3
    line = one_line(r.stderr)
    assert line.startswith("latctld: CAN interface 'lo': ")
    assert "no SocketCAN" in line or "not a CAN interface" in line


def test_missing_trajectory_is_not_a_startup_error_but_vcan9_is():
    # --traj naming nothing must not change the outcome: the interface error is what stops it
    r = latctld("--can", "vcan9", "--traj", "/latctl_nothing_here")
    assert r.returncode == 3 and "vcan9" in r.stderr


# ---------------------------------------------------------------------- vcan session
SAMPLES = 160
BAD_CHECKSUM_AT = 100
SPEED_M_S = 10.0
OFFSET_Y_M = 0.5        # the car runs 0.5 m left of a straight path along +x
HOLD_CYCLES = 50        # --engage-hold-ms 500 at 100 Hz
HUP_AT = (70, 80)       # SIGHUP before these samples: first a corrupt table file, then a good one
DT = 0.01


def pack(name: str, signals: dict, counter: int, corrupt: bool = False) -> list:
    msg = DB.get_message_by_name(name)
    data = bytearray(msg.encode(dict(signals, COUNTER=counter, CHECKSUM=0)))
    crc = Crc8SaeJ1850.calc(bytes([msg.frame_id >> 8, msg.frame_id & 0xFF]) + bytes(data[:7]))
    data[7] = crc ^ 0xFF if corrupt else crc
    return [msg.frame_id, bytes(data).hex()]


def sample_frames(k: int) -> list:
    c = k % 16
    return [pack("VEHICLE_SPEED", {"VX": SPEED_M_S, "VY": 0.0}, c),
            pack("YAW_RATE", {"YAW_RATE": 0.0}, c),
            # an ideal EPS: the session script puts the last STEER_ANGLE into ROAD_WHEEL_ANGLE
            pack("STEERING_STATUS", {"ROAD_WHEEL_ANGLE": 0.0, "DRIVER_TORQUE": 0.0,
                                     "EPS_STATE": 2}, c),
            pack("ADAS_REQUEST", {"ENGAGE": 1}, c),
            pack("POSE_XY", {"X": round(SPEED_M_S * DT * k, 3), "Y": OFFSET_Y_M}, c,
                 corrupt=k == BAD_CHECKSUM_AT),
            pack("POSE_HEADING", {"HEADING": 0.0}, c)]


def decode(frame_id: int, hexdata: str) -> tuple[str, dict]:
    data = bytes.fromhex(hexdata)
    msg = DB.get_message_by_frame_id(frame_id)
    crc = Crc8SaeJ1850.calc(bytes([frame_id >> 8, frame_id & 0xFF]) + data[:7])
    assert data[7] == crc, f"{msg.name} {hexdata}: CHECKSUM {data[7]:#04x}, CRC-8 says {crc:#04x}"
    return msg.name, msg.decode(data, decode_choices=False)


def counters_step_by_one(values: list[int]) -> bool:
    return all((b - a) % 16 == 1 for a, b in zip(values, values[1:]))


@pytest.fixture(scope="module")
def session(tmp_path_factory):
    assert VCAN_RUN.exists(), "build/bin/vcan-run is missing: run make"
    tmp = tmp_path_factory.mktemp("vcan")
    name = f"/latctl_cli_test_{id(tmp)}"
    x = np.arange(0.0, 400.0, 0.5)
    with TrajShmWriter(name, capacity=len(x)) as w:  # the real writer, on the host's /dev/shm
        w.publish(np.column_stack([x, np.zeros_like(x), np.zeros_like(x), np.zeros_like(x)]))
    shutil.copyfile(shm_path(name), tmp / "traj.shm")
    unlink(name)
    trace = tmp / "trace.csv"
    table = tmp / "table.bin"  # the daemon's table file, swapped under it before each SIGHUP
    shutil.copyfile(TABLE, table)
    shutil.copyfile(TABLE, tmp / "good.bin")
    corrupt = bytearray(TABLE.read_bytes())
    corrupt[len(corrupt) // 2] ^= 0x01
    (tmp / "corrupt.bin").write_bytes(bytes(corrupt))
    plan = {"latctld": str(LATCTLD), "shm_name": name, "shm_file": str(tmp / "traj.shm"),
            "samples": [sample_frames(k) for k in range(SAMPLES)],
            "timer": {"extra": ["--no-rt"], "traj": "/latctl_absent"}, "timer_s": 1.5,
            "session": {"extra": ["--no-rt"], "trigger": "frame", "table": str(table),
                        "engage_hold_ms": 500, "traj_stale_ms": 0, "trace": str(trace)},
            "table": str(table), "hup_at": list(HUP_AT),
            "hup_files": [str(tmp / "corrupt.bin"), str(tmp / "good.bin")],
            "echo_steering": True}
    (tmp / "plan.json").write_text(json.dumps(plan))
    # this checkout's package first, whatever tree the venv's editable install points at
    cmd = [str(VCAN_RUN), "--timeout", "400", "--", "env",
           f"PYTHONPATH={ROOT / 'host_tools' / 'python'}", str(ROOT / ".venv" / "bin" / "python"),
           str(SESSION), str(tmp / "plan.json"), str(tmp / "out.json")]
    r = subprocess.run(cmd, capture_output=True, text=True, timeout=500, cwd=ROOT)
    assert r.returncode == 0, r.stdout + r.stderr
    out = json.loads((tmp / "out.json").read_text())
    out["trace"] = np.genfromtxt(trace, delimiter=",", names=True)
    out["table"] = str(table)
    return out


def test_session_every_sample_gets_its_three_frames_with_crc_and_counters(session):
    replies = session["replies"]
    assert len(replies) == SAMPLES, session["stderr"]
    assert all([fid for fid, _ in r] == [0x200, 0x201, 0x202] for r in replies)
    cmds = [decode(*r[0])[1] for r in replies] + [decode(*session["final"][0])[1]]
    stats = [decode(*r[1])[1] for r in replies]
    assert counters_step_by_one([int(m["COUNTER"]) for m in cmds])
    assert counters_step_by_one([int(m["COUNTER"]) for m in stats])


def test_session_engages_after_the_hold_and_steers_towards_the_path(session):
    cmds = [decode(*r[0])[1] for r in session["replies"]]
    stats = [decode(*r[1])[1] for r in session["replies"]]
    # the first sample has every stream and the trajectory: READY, then ACTIVE after the hold
    assert [s["STATE"] for s in stats[:HOLD_CYCLES]] == [STATE["READY"]] * HOLD_CYCLES
    assert all(s["FAULTS"] == 0 and c["ACTIVE"] == 0 and c["STEER_ANGLE"] == 0
               for s, c in zip(stats[:HOLD_CYCLES], cmds))
    active = range(HOLD_CYCLES, BAD_CHECKSUM_AT)
    assert all(stats[k]["STATE"] == STATE["ACTIVE"] and cmds[k]["ACTIVE"] == 1 for k in active)
    # 0.5 m left of a straight path, heading along it: e_d = +0.5, e_phi = 0 (geometry)
    for k in range(BAD_CHECKSUM_AT):
        assert stats[k]["LAT_ERROR"] == pytest.approx(OFFSET_Y_M, abs=1.5e-3)
        assert stats[k]["HEADING_ERROR"] == pytest.approx(0.0, abs=2e-4)
    # steering right (negative), bumpless from the held 0 rad (the first active cycle has no
    # error feedback yet: the engage blend starts at 0), within the rate limit
    angles = [0.0] + [cmds[k]["STEER_ANGLE"] for k in active]
    assert all(a <= 0 for a in angles[1:]) and all(a < 0 for a in angles[3:])
    max_rate = vehicle_value("max_steer_rate")
    assert np.all(np.abs(np.diff(angles)) <= max_rate * DT + 1.5e-4)


def test_session_bad_checksum_disengages_in_that_cycle_and_reengages_after_the_hold(session):
    cmds = [decode(*r[0])[1] for r in session["replies"]]
    stats = [decode(*r[1])[1] for r in session["replies"]]
    f = BAD_CHECKSUM_AT
    assert stats[f]["STATE"] == STATE["FAULT"]
    assert stats[f]["FAULTS"] == FAULT_BITS["CHECKSUM_ERROR"]
    assert cmds[f]["ACTIVE"] == 0
    # echoes the measured angle, which the ideal EPS holds at the last active command
    assert cmds[f]["STEER_ANGLE"] == cmds[f - 1]["STEER_ANGLE"]
    ready = range(f + 1, f + 1 + HOLD_CYCLES)
    assert all(stats[k]["STATE"] == STATE["READY"] and cmds[k]["ACTIVE"] == 0 for k in ready)
    assert all(stats[k]["FAULTS"] == 0 for k in ready)
    assert all(stats[k]["STATE"] == STATE["ACTIVE"] and cmds[k]["ACTIVE"] == 1
               for k in range(f + 1 + HOLD_CYCLES, SAMPLES))


def test_session_sighup_reload_keeps_steering(session):
    # the engage test checks 50..99 stay ACTIVE and within the rate limit across both reloads
    log = session["stderr"]
    assert (f"latctld: SIGHUP: table reload failed, keeping the table in use: "
            f"table: {session['table']}: ") in log
    assert "CRC" in log.split("table reload failed", 1)[1].splitlines()[0].upper()
    assert f"latctld: SIGHUP: table '{session['table']}' reloaded" in log
    assert log.index("reload failed") < log.index("reloaded")


def test_session_sigterm_sends_inactive_final_frame_and_exits_0(session):
    assert session["rc"] == 0, session["stderr"]
    name, final = decode(*session["final"][0])
    last = decode(*session["replies"][-1][0])[1]
    assert name == "STEERING_CMD" and final["ACTIVE"] == 0
    assert final["STEER_ANGLE"] == last["STEER_ANGLE"]


def test_session_trace_matches_the_frames(session):
    tr = session["trace"]
    stats = [decode(*r[1])[1] for r in session["replies"]]
    cmds = [decode(*r[0])[1] for r in session["replies"]]
    assert len(tr) == SAMPLES
    assert np.allclose(tr["time_s"], np.arange(SAMPLES) * DT)  # frame mode: sample clock
    assert list(tr["state"]) == [s["STATE"] for s in stats]
    assert list(tr["faults"]) == [s["FAULTS"] for s in stats]
    assert np.allclose(tr["vx"], SPEED_M_S)
    engage = [decode(*r[2])[1] for r in session["replies"]]
    clamped = 0
    for k, c in enumerate(cmds):
        if c["ACTIVE"] and not engage[k]["ENVELOPE_CLAMP"]:
            assert tr["delta"][k] == pytest.approx(c["STEER_ANGLE"], abs=0.6e-4)
        elif c["ACTIVE"]:  # the envelope sent less change than the core asked for
            clamped += 1
            assert abs(c["STEER_ANGLE"] - cmds[k - 1]["STEER_ANGLE"]) < \
                abs(tr["delta"][k] - cmds[k - 1]["STEER_ANGLE"])
    assert clamped <= 20 and engage[-1]["ENVELOPE_CLAMP_COUNT"] == clamped


def test_timer_mode_reports_why_it_waits(session):
    probe = session["timer"]
    assert probe["rc"] == 0, probe["stderr"]
    frames = [(t, *decode(fid, data)) for t, fid, data in probe["frames"]]
    status = [(t, s) for t, name, s in frames if name == "LATCTL_STATUS"]
    steering = [s for _, name, s in frames if name == "STEERING_CMD"]
    assert len(status) >= 5 and len(steering) == len(status) + 1  # + the final frame
    waiting = (FAULT_BITS["SPEED_TIMEOUT"] | FAULT_BITS["YAW_RATE_TIMEOUT"]
               | FAULT_BITS["POSE_TIMEOUT"] | FAULT_BITS["NO_TRAJ"]
               | FAULT_BITS["INTEGRATION_TIMEOUT"])
    # INIT while only waiting for first data; a missed tick (the emulated VM on a busy host
    # misses many) is a fault of its own, CYCLE_OVERRUN: FAULT from then on (never INIT again)
    faulted = False
    for _, s in status:
        assert s["FAULTS"] & waiting == waiting
        assert s["FAULTS"] & ~(waiting | FAULT_BITS["CYCLE_OVERRUN"]) == 0
        faulted = faulted or s["FAULTS"] != waiting
        assert s["STATE"] == (STATE["FAULT"] if faulted else STATE["INIT"])
    assert all(s["ACTIVE"] == 0 and s["STEER_ANGLE"] == 0 for s in steering)
    assert counters_step_by_one([int(s["COUNTER"]) for _, s in status])
    assert counters_step_by_one([int(s["COUNTER"]) for s in steering])
