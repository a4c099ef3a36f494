"""One latctld session on vcan0, run inside `build/bin/vcan-run` by test_latctld_cli.py.

Everything that needs cantools or numpy happens outside the VM (importing them there costs
about a minute under emulation): the test packs every input frame beforehand and writes the
trajectory shm object with the real writer into a file. This script runs latctld through the
project's harness (latctl.harness, which needs neither): the object goes into the VM's /dev/shm,
latctld starts (frame trigger: one cycle per POSE_HEADING), each sample's frames are sent and
the three output frames of each cycle recorded, then latctld is stopped with SIGTERM and the
final frame, its exit status and its log are recorded, as JSON.

Before that, a timer-mode probe: latctld with the plan's `timer` options runs for `timer_s`
seconds with no inputs and no trajectory; every output frame is recorded (with its kernel time)
and it is stopped with SIGINT.

usage: python latctld_vcan_session.py PLAN.json OUT.json
  PLAN.json: {"latctld": PATH, "shm_name": "/x", "shm_file": PATH,
              "samples": [[[id, hex], ...], ...],
              "timer": {latctld options}, "timer_s": S, "session": {latctld options},
              "table": PATH, "hup_at": [k, ...], "hup_files": [PATH, ...],
              "echo_steering": true}
  latctld options: the keyword arguments of latctl.harness.daemon.latctld_args.
  Before sample hup_at[i], hup_files[i] is copied over `table` and latctld gets SIGHUP.
  echo_steering: an ideal EPS — each STEERING_STATUS (0x104) goes out with ROAD_WHEEL_ANGLE
  (bytes 0..1, the same 16-bit 1e-4 rad layout as STEER_ANGLE) = the last STEER_ANGLE latctld
  sent, its CHECKSUM made again (CRC-8/SAE-J1850 by crccheck).
"""

from __future__ import annotations

import json
import shutil
import signal
import sys
import time
from pathlib import Path

import can
from crccheck.crc import Crc8SaeJ1850

from latctl.harness import LatctldOnVcan

IFACE = "vcan0"
OUTPUT_IDS = (0x200, 0x201, 0x202)
STEERING_STATUS_ID = 0x104
STOP_TIMEOUT_S = 20.0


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


def echo_angle(fid: int, data: bytes, last_cmd_hex: str | None) -> bytes:
    """STEERING_STATUS carrying the last commanded angle as the measured one (see usage)."""
    if fid != STEERING_STATUS_ID or last_cmd_hex is None:
        return data
    out = bytearray(data)
    out[0:2] = bytes.fromhex(last_cmd_hex)[0:2]
    out[7] = Crc8SaeJ1850.calc(bytes([fid >> 8, fid & 0xFF]) + bytes(out[:7]))
    return bytes(out)


def options(opts: dict) -> dict:
    """JSON's latctld options as latctld_args takes them (paths, a tuple of extra args)."""
    out = dict(opts)
    for k in ("vehicle", "table", "trace"):
        if k in out:
            out[k] = Path(out[k])
    out["extra"] = tuple(out.get("extra", ()))
    return out


def timer_probe(plan: dict, log: Path) -> dict:
    frames = []
    with LatctldOnVcan(IFACE, log=log, rx_ids=OUTPUT_IDS, latctld=Path(plan["latctld"]),
                       **options(plan["timer"])) as s:
        deadline = time.monotonic() + plan["timer_s"]
        while time.monotonic() < deadline:
            m = s.bus.recv(0.1)
            if m is not None and m.arbitration_id in OUTPUT_IDS:
                frames.append([m.timestamp, m.arbitration_id, bytes(m.data).hex()])
        rep = s.stop(signal.SIGINT, STOP_TIMEOUT_S)
        while (m := s.bus.recv(0.5)) is not None:  # the final frame, and any still queued
            frames.append([m.timestamp, m.arbitration_id, bytes(m.data).hex()])
    return {"frames": frames, "rc": rep.returncode, "stderr": rep.log}


def main() -> int:
    plan_path, out_path = sys.argv[1], Path(sys.argv[2])
    with open(plan_path) as f:
        plan = json.load(f)
    probe = timer_probe(plan, out_path.with_name("timer.latctld.log"))  # before the shm exists
    replies = []
    with LatctldOnVcan(IFACE, log=out_path.with_name("session.latctld.log"),
                       traj=plan["shm_name"], traj_file=Path(plan["shm_file"]),
                       rx_ids=OUTPUT_IDS, latctld=Path(plan["latctld"]),
                       **options(plan["session"])) as s:
        # (frame mode sends nothing before the first sample: the harness waited for the
        # start-up line)
        hup = dict(zip(plan["hup_at"], plan["hup_files"]))
        for k, frames in enumerate(plan["samples"]):
            if k in hup:  # swap the table file and ask for a reload between two samples
                shutil.copyfile(hup[k], plan["table"])
                s.daemon.send_signal(signal.SIGHUP)
                time.sleep(0.5)
            last_cmd = replies[-1][0][1] if replies and replies[-1] and plan.get("echo_steering") \
                else None
            for fid, data in frames:
                s.bus.send(can.Message(arbitration_id=fid,
                                       data=echo_angle(fid, bytes.fromhex(data), last_cmd),
                                       is_extended_id=False))
            replies.append(recv_outputs(s.bus, 3, 5.0))
            if not replies[-1]:
                break  # latctld is not answering (it died at start?): the test will say so
        rep = s.stop(signal.SIGTERM, STOP_TIMEOUT_S)
        final = recv_outputs(s.bus, 1, 5.0)  # already queued on our socket
    with open(out_path, "w") as f:
        json.dump({"replies": replies, "final": final, "rc": rep.returncode, "stderr": rep.log,
                   "timer": probe}, f)
    return 0


if __name__ == "__main__":
    sys.exit(main())
