"""One latctld session on vcan0, run inside `build/bin/vcan-run` by test_latctld_cli.py.

Everything that needs cantools or numpy happens outside the VM (importing them there costs
about a minute under emulation): the test packs every input frame beforehand and writes the
trajectory shm object with the real writer into a file. This script only puts that object into
the VM's /dev/shm, starts latctld (frame trigger: one cycle per POSE_HEADING), sends each
sample's frames with python-can and records the three output frames of each cycle, then stops
latctld with SIGTERM and records the final frame and its exit status, as JSON.

Before that, a timer-mode probe: `timer_cmd` runs for `timer_s` seconds with no inputs and no
trajectory; every output frame is recorded (with its kernel time) and it is stopped with SIGINT.

usage: python latctld_vcan_session.py PLAN.json OUT.json LATCTLD [ARGS...]
  PLAN.json: {"shm_name": "/x", "shm_file": PATH, "samples": [[[id, hex], ...], ...],
              "timer_cmd": [...], "timer_s": S,
              "table": PATH, "hup_at": [k, ...], "hup_files": [PATH, ...],
              "echo_steering": true}
  Before sample hup_at[i], hup_files[i] is copied over `table` and latctld gets SIGHUP.
  echo_steering: an ideal EPS — each STEERING_STATUS (0x104) goes out with ROAD_WHEEL_ANGLE
  (bytes 0..1, the same 16-bit 1e-4 rad layout as STEER_ANGLE) = the last STEER_ANGLE latctld
  sent, its CHECKSUM made again (CRC-8/SAE-J1850 by crccheck).
"""

from __future__ import annotations

import json
import os
import shutil
import signal
import subprocess
import sys
import time

import can
from crccheck.crc import Crc8SaeJ1850

OUTPUT_IDS = (0x200, 0x201, 0x202)


def recv_outputs(bus: can.BusABC, want: int, timeout_s: float) -> list[list]:
    got: list[list] = []
    deadline = time.monotonic() + timeout_s
    while len(got) < want:
        left = deadline - time.monotonic()
        if left <= 0:
            break
        m = bus.recv(left)
        if m is not None and m.arbitration_id in OUTPUT_IDS:
            got.append([m.arbitration_id, bytes(m.data).hex()])
    return got


STEERING_STATUS_ID = 0x104


def echo_angle(fid: int, data: bytes, last_cmd_hex: str | None) -> bytes:
    """STEERING_STATUS carrying the last commanded angle as the measured one (see usage)."""
    if fid != STEERING_STATUS_ID or last_cmd_hex is None:
        return data
    out = bytearray(data)
    out[0:2] = bytes.fromhex(last_cmd_hex)[0:2]
    out[7] = Crc8SaeJ1850.calc(bytes([fid >> 8, fid & 0xFF]) + bytes(out[:7]))
    return bytes(out)


def stop(proc: subprocess.Popen, sig: int) -> tuple[int | None, str]:
    proc.send_signal(sig)
    try:
        _, err = proc.communicate(timeout=20)
        return proc.returncode, err
    except subprocess.TimeoutExpired:
        proc.kill()
        _, err = proc.communicate()
        return None, err


def timer_probe(bus: can.BusABC, cmd: list[str], seconds: float) -> dict:
    proc = subprocess.Popen(cmd, stderr=subprocess.PIPE, text=True)
    startup = proc.stderr.readline()
    frames = []
    deadline = time.monotonic() + seconds
    while time.monotonic() < deadline:
        m = bus.recv(0.1)
        if m is not None and m.arbitration_id in OUTPUT_IDS:
            frames.append([m.timestamp, m.arbitration_id, bytes(m.data).hex()])
    rc, err = stop(proc, signal.SIGINT)
    while (m := bus.recv(0.5)) is not None:  # the final frame, and any still queued
        frames.append([m.timestamp, m.arbitration_id, bytes(m.data).hex()])
    return {"frames": frames, "rc": rc, "stderr": startup + err}


def main() -> int:
    plan_path, out_path, cmd = sys.argv[1], sys.argv[2], sys.argv[3:]
    with open(plan_path) as f:
        plan = json.load(f)
    shm_path = "/dev/shm/" + plan["shm_name"].lstrip("/")
    filters = [{"can_id": i, "can_mask": 0x7FF, "extended": False} for i in OUTPUT_IDS]
    bus = can.interface.Bus(channel="vcan0", interface="socketcan", can_filters=filters)
    probe = timer_probe(bus, plan["timer_cmd"], plan["timer_s"])  # before the shm exists
    shutil.copyfile(plan["shm_file"], shm_path)
    proc = subprocess.Popen(cmd + ["--traj", plan["shm_name"]], stderr=subprocess.PIPE, text=True)
    # frame mode sends nothing before the first sample: wait for the start-up line
    startup = proc.stderr.readline()
    replies = []
    hup = dict(zip(plan["hup_at"], plan["hup_files"]))
    for k, frames in enumerate(plan["samples"]):
        if k in hup:  # swap the table file and ask for a reload between two samples
            shutil.copyfile(hup[k], plan["table"])
            proc.send_signal(signal.SIGHUP)
            time.sleep(0.5)
        last_cmd = replies[-1][0][1] if replies and replies[-1] and plan.get("echo_steering") \
            else None
        for fid, data in frames:
            bus.send(can.Message(arbitration_id=fid,
                                 data=echo_angle(fid, bytes.fromhex(data), last_cmd),
                                 is_extended_id=False))
        replies.append(recv_outputs(bus, 3, 5.0))
        if not replies[-1]:
            break  # latctld is not answering (it died at start?): the test will say so
    rc, err = stop(proc, signal.SIGTERM)
    final = recv_outputs(bus, 1, 5.0)  # already queued on our socket
    bus.shutdown()
    os.unlink(shm_path)
    with open(out_path, "w") as f:
        json.dump({"replies": replies, "final": final, "rc": rc, "stderr": startup + err,
                   "timer": probe}, f)
    return 0


if __name__ == "__main__":
    sys.exit(main())
