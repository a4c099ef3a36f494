"""The app on a microcontroller: recorded latctld sessions replayed on the Cortex-M4F image.

One VM boot (record_session.py) drives the real latctld (--trigger frame, lock-step) through
HIL scenarios on vcan — lane changes, a frame fault, an EPS fault, a driver override — and
records the bus. On the host each log becomes a frame stream (latctl-mcu-stream) that the
Cortex-M4F image (build/mcu/mcu-m4f.elf: the same app, CAN layer, envelope, vehicle-file
parser and A/B slot code, its table read from the image's flash region) replays under
qemu-system-arm -M mps2-an386; every STEERING_CMD, LATCTL_STATUS and LATCTL_ENGAGE_STATUS it
sends must equal the recorded one bit for bit, in number and order (frames compared as bytes,
decoded with cantools only to show what the scenario did). The host build of the same main
loop (mcu-app-host) must give the same bytes too.
The Cortex-M0 image (mcu-m0.elf: the app on the fixed-point core, APP_CORE_FIXED) must send
exactly what the host's build of the fixed-core app (mcu-app-host-fixed) sends; against
latctld's float core its STEER_ANGLE stays within a few DBC steps.

MCU_REPLAY_REC=DIR reuses a recording made before (record_session.py's output) instead of
booting the VM.
"""
from __future__ import annotations

import json
import os
import subprocess
from pathlib import Path

import cantools
import numpy as np
import pytest

REPO = Path(__file__).resolve().parents[2]
BIN = REPO / "build" / "bin"
VCAN_RUN = BIN / "vcan-run"
M4F_ELF = REPO / "build" / "mcu" / "mcu-m4f.elf"
M0_ELF = REPO / "build" / "mcu" / "mcu-m0.elf"
FLASH_IMG = REPO / "build" / "mcu" / "flash.img"
OUT = REPO / "build" / "mcu-replay" / "rec"
DB = cantools.database.load_file(str(REPO / "dbc" / "latctl.dbc"))
OUTPUT_IDS = {DB.get_message_by_name(n).frame_id: n
              for n in ("STEERING_CMD", "LATCTL_STATUS", "LATCTL_ENGAGE_STATUS")}
SCENARIOS = ["iso-dlc-60", "s-curve", "fault-bad-checksum", "eps-perm-fault", "driver-override"]
QEMU_BASE = ["qemu-system-arm", "-nographic", "-monitor", "none", "-serial", "none",
             "-chardev", "stdio,id=semi", "-semihosting-config",
             "enable=on,target=native,chardev=semi"]
QEMU = QEMU_BASE + ["-M", "mps2-an386", "-kernel", str(M4F_ELF)]
# Cortex-M0 code (ARMv6-M) on the an385's Cortex-M3 (mk/86-mcu.mk says why not the microbit)
QEMU_M0 = QEMU_BASE + ["-M", "mps2-an385", "-kernel", str(M0_ELF)]


@pytest.fixture(scope="module")
def recording() -> Path:
    given = os.environ.get("MCU_REPLAY_REC")
    if given:
        return Path(given)
    OUT.mkdir(parents=True, exist_ok=True)
    for old in OUT.iterdir():
        if old.is_file():
            old.unlink()
    proc = subprocess.run([str(VCAN_RUN), "--timeout", "1500", "--",
                           str(REPO / ".venv/bin/python"), str(REPO / "tests/mcu/record_session.py"),
                           str(OUT), *SCENARIOS],
                          cwd=REPO, capture_output=True, text=True, timeout=1600)
    (OUT.parent / "vm-run.log").write_text(proc.stdout + proc.stderr)
    assert proc.returncode == 0, proc.stdout[-2000:] + proc.stderr[-2000:]
    return OUT


def recorded_outputs(log: Path) -> dict[int, list[bytes]]:
    """latctld's frames of each output ID, in log order."""
    frames: dict[int, list[bytes]] = {i: [] for i in OUTPUT_IDS}
    for line in log.read_text().splitlines():
        parts = line.split()
        if len(parts) >= 3 and "#" in parts[2]:
            fid, data = parts[2].split("#")
            if int(fid, 16) in frames:
                frames[int(fid, 16)].append(bytes.fromhex(data))
    return frames


def replayed_outputs(out: Path) -> dict[int, list[bytes]]:
    """The image's frames (mcu_stream_frame_t records: id u32, len u8, 3 pad, data[8])."""
    frames: dict[int, list[bytes]] = {i: [] for i in OUTPUT_IDS}
    for rec in np.fromfile(out, dtype=np.uint8).reshape(-1, 16):
        fid = int.from_bytes(bytes(rec[:4]), "little")
        frames[fid].append(bytes(rec[8:8 + int(rec[4])]))
    return frames


def make_stream(recording: Path, name: str, work: Path) -> Path:
    vehicle = json.loads((recording / "manifest.json").read_text())[name]["vehicle"]
    stream = work / "mcu-in.bin"
    subprocess.run([str(BIN / "latctl-mcu-stream"), "--vehicle", vehicle, "--traj",
                    str(recording / f"{name}.path.csv"), str(recording / f"{name}.can.log"),
                    str(stream)], check=True, capture_output=True, text=True)
    return stream


def run_m4f(work: Path, qemu: list[str] = QEMU) -> str:
    r = subprocess.run(qemu, cwd=work, capture_output=True, text=True, timeout=600)
    assert r.returncode == 0, r.stdout + r.stderr
    return r.stdout


@pytest.mark.parametrize("name", SCENARIOS)
def test_m4f_image_sends_latctlds_frames_bit_for_bit(recording, tmp_path, name):
    assert json.loads((recording / "manifest.json").read_text())[name]["passed"]
    make_stream(recording, name, tmp_path)
    report = run_m4f(tmp_path)
    assert "table from slot B" in report  # the newer of the two slots latctl-flash wrote
    got = replayed_outputs(tmp_path / "mcu-out.bin")
    want = recorded_outputs(recording / f"{name}.can.log")
    for fid, label in OUTPUT_IDS.items():
        assert len(want[fid]) > 300, f"{name}: too few {label} recorded"
        assert len(got[fid]) == len(want[fid]), f"{name} {label}: {len(got[fid])} vs {len(want[fid])}"
        bad = [k for k, (g, w) in enumerate(zip(got[fid], want[fid])) if g != w]
        assert not bad, f"{name} {label}: first difference at frame {bad[0]}: " \
                        f"{got[fid][bad[0]].hex()} vs latctld {want[fid][bad[0]].hex()}"
    print(f"{name}: {', '.join(f'{len(got[f])} {n}' for f, n in OUTPUT_IDS.items())} identical")
    # the host build of the same main loop gives the same bytes
    subprocess.run([str(BIN / "mcu-app-host"), str(FLASH_IMG), str(tmp_path / "mcu-in.bin"),
                    str(tmp_path / "host-out.bin")], check=True, capture_output=True)
    assert (tmp_path / "host-out.bin").read_bytes() == (tmp_path / "mcu-out.bin").read_bytes()


def status_signals(frames: list[bytes], name: str) -> list[dict]:
    msg = DB.get_message_by_name(name)
    return [msg.decode(f, decode_choices=False) for f in frames]


def test_the_replays_cover_steering_and_faults(recording):
    """What the sessions did, read from latctld's own frames: steering (ACTIVE) in each, and
    the fault sessions raise fault bits or a non-ACTIVE reason while driving."""
    sid = DB.get_message_by_name("LATCTL_STATUS").frame_id
    cmd = DB.get_message_by_name("STEERING_CMD").frame_id
    eid = DB.get_message_by_name("LATCTL_ENGAGE_STATUS").frame_id
    for name in SCENARIOS:
        rec = recorded_outputs(recording / f"{name}.can.log")
        active = sum(int(s["ACTIVE"]) for s in status_signals(rec[cmd], "STEERING_CMD"))
        assert active > 100, f"{name}: latctld hardly steered"
        faults = [int(s["FAULTS"]) for s in status_signals(rec[sid], "LATCTL_STATUS")]
        reasons = {int(s["INACTIVE_REASON"]) for s in status_signals(rec[eid], "LATCTL_ENGAGE_STATUS")}
        if name in ("fault-bad-checksum", "eps-perm-fault", "driver-override"):
            assert any(faults[50:]) or len(reasons) > 2, f"{name}: no fault or reason seen"


def test_an_altered_input_frame_changes_the_replay(recording, tmp_path):
    """The comparison can fail: one YAW_RATE payload byte changed mid-run (its CHECKSUM no
    longer matches) makes the image's frames differ from latctld's from that cycle on."""
    stream = make_stream(recording, "iso-dlc-60", tmp_path)
    raw = bytearray(stream.read_bytes())
    yaw_id = DB.get_message_by_name("YAW_RATE").frame_id
    n_frames = int.from_bytes(raw[40:44], "little")
    first = len(raw) - 16 * n_frames
    hits = [first + 16 * k for k in range(n_frames)
            if int.from_bytes(raw[first + 16 * k:first + 16 * k + 4], "little") == yaw_id]
    raw[hits[len(hits) // 2] + 8] ^= 0x01
    stream.write_bytes(bytes(raw))
    run_m4f(tmp_path)
    got = replayed_outputs(tmp_path / "mcu-out.bin")
    want = recorded_outputs(recording / "iso-dlc-60.can.log")
    sid = DB.get_message_by_name("LATCTL_STATUS").frame_id
    bad = [k for k, (g, w) in enumerate(zip(got[sid], want[sid])) if g != w]
    assert bad and abs(bad[0] - len(hits) // 2) <= 2


STEP_RAD = DB.get_message_by_name("STEERING_CMD").get_signal_by_name("STEER_ANGLE").scale


@pytest.mark.parametrize("name", SCENARIOS)
def test_m0_fixed_core_image_sends_the_host_fixed_core_frames_bit_for_bit(recording, tmp_path,
                                                                          name):
    make_stream(recording, name, tmp_path)
    run_m4f(tmp_path, QEMU_M0)
    subprocess.run([str(BIN / "mcu-app-host-fixed"), str(FLASH_IMG), str(tmp_path / "mcu-in.bin"),
                    str(tmp_path / "host-out.bin")], check=True, capture_output=True)
    got = (tmp_path / "mcu-out.bin").read_bytes()
    assert got == (tmp_path / "host-out.bin").read_bytes()
    # the fixed core against latctld's float core: the same frames in number, angles close
    fixed = replayed_outputs(tmp_path / "mcu-out.bin")
    want = recorded_outputs(recording / f"{name}.can.log")
    cmd = DB.get_message_by_name("STEERING_CMD")
    a = np.array([cmd.decode(f)["STEER_ANGLE"] for f in fixed[cmd.frame_id]])
    b = np.array([cmd.decode(f)["STEER_ANGLE"] for f in want[cmd.frame_id]])
    assert len(a) == len(b)
    steps = np.abs(a - b) / STEP_RAD
    same = sum(f == w for f, w in zip(fixed[cmd.frame_id], want[cmd.frame_id]))
    print(f"{name}: M0 fixed == host fixed ({len(got) // 16} frames); vs latctld float: "
          f"{same}/{len(a)} STEERING_CMD identical, worst {steps.max():.0f} DBC steps")
    assert steps.max() <= 3
