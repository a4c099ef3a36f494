"""Benchmark 4: latctld end to end on vcan — from the kernel receive timestamp of the frame that
closes a sample (POSE_HEADING) to the transmit of STEERING_CMD, and the timer's cycle jitter.

  e2e_vcan.py frames --cycles N --out FRAMES.bin      (the vehicle's frames, encoded beforehand:
                                                       room for 2·N + the warm-up samples)
  e2e_vcan.py measure --cycles N --frames FRAMES.bin --out R.json  (inside build/bin/vcan-run)
  e2e_vcan.py report R.json                            (formats build/bench/4-e2e.md)
  e2e_vcan.py skipped WHY                              (says in 4-e2e.md why it did not run)

`measure` runs build/bin/latctld twice through the project's harness (latctl.harness: a straight
trajectory in shared memory, the daemon, its start line, its teardown) —
`--trigger frame` (each POSE_HEADING runs a cycle at once: the latency figure) and
`--trigger timer` (the 100 Hz timerfd: the jitter figure) — and plays the vehicle at 100 Hz
(VEHICLE_SPEED, YAW_RATE, STEERING_STATUS, ADAS_REQUEST, POSE_XY, POSE_HEADING with COUNTER and
CRC, encoded beforehand from the DBC with cantools and replayed by build/bin/bench-can-probe,
bench/can_probe.c), driving along the path at 10 m/s with ENGAGE on and the EPS active, so the
daemon engages and steers. The probe's second raw CAN socket with SO_TIMESTAMPNS sees every
frame on the bus with its kernel receive stamp: on vcan the frame a sender transmits is stamped
once, as it is looped back, so the stamp of POSE_HEADING is the one latctld's socket gets, and
the stamp of STEERING_CMD is its transmit time. Latency = stamp(first STEERING_CMD after a POSE_HEADING) − stamp(that POSE_HEADING).
Jitter = the intervals between STEERING_CMD stamps in timer mode minus the 10 ms period; the
daemon's own wake-latency histogram (printed at exit) is reported beside it.
"""

from __future__ import annotations

import argparse
import json
import platform
import signal
import struct
import subprocess
import sys
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "host_tools" / "python"))

PERIOD_S = 0.01
SPEED = 10.0
# on the path: the frames are encoded beforehand, so the road-wheel angle cannot follow the
# command, and a wheel 0.05 rad off the command for 0.3 s is ACTUATOR_MISMATCH (measured: 0.2 m
# off, latctld steered 1.4 s and then latched it)
OFFSET_M = 0.0
POSE_HEADING_ID, STEERING_CMD_ID = 0x103, 0x200
CAN_FRAME = struct.Struct("=IB3x8s")
TRAJ_NAME = "/latctl_bench"
WARMUP = 100  # cycles left out: start-up and the engage hold
FRAMES_PER_SAMPLE = 6
EPS_ACTIVE = 2  # STEERING_STATUS.EPS_STATE ACTIVE (dbc/latctl.dbc VAL_), as the robustness rig sends


def vehicle_frames(samples: int) -> bytes:
    """`samples` groups of VEHICLE_SPEED, YAW_RATE, STEERING_STATUS, ADAS_REQUEST, POSE_XY,
    POSE_HEADING (struct can_frame records), encoded from the DBC with cantools and sealed
    (COUNTER, CRC), moving along +x at SPEED, OFFSET_M to the left of the path. ENGAGE is on, the
    EPS active (without those two streams latctld stays in INIT with INTEGRATION_TIMEOUT);
    the road-wheel angle stays 0, the command on the path."""
    import cantools

    from latctl.can_checksum import seal
    db = cantools.database.load_file(str(ROOT / "dbc" / "latctl.dbc"))
    out = bytearray()
    for k in range(samples):
        x = 5.0 + SPEED * PERIOD_S * k
        for name, sig in (("VEHICLE_SPEED", {"VX": SPEED, "VY": 0.0}),
                          ("YAW_RATE", {"YAW_RATE": 0.0}),
                          ("STEERING_STATUS", {"ROAD_WHEEL_ANGLE": 0.0, "DRIVER_TORQUE": 0.0,
                                               "EPS_STATE": EPS_ACTIVE}),
                          ("ADAS_REQUEST", {"ENGAGE": 1}),
                          ("POSE_XY", {"X": round(x, 3), "Y": OFFSET_M}),
                          ("POSE_HEADING", {"HEADING": 0.0})):
            msg = db.get_message_by_name(name)
            payload = msg.encode({**sig, "COUNTER": k % 16, "CHECKSUM": 0})
            out += CAN_FRAME.pack(msg.frame_id, 8, seal(msg.frame_id, payload))
    return bytes(out)


def straight_points(length_m: float) -> np.ndarray:
    xs = np.arange(0.0, length_m, 1.0)
    return np.column_stack([xs, np.zeros_like(xs), np.zeros_like(xs), np.zeros_like(xs)])


def run_daemon(trigger: str, frames: Path, table: str, commands: int,
               points: np.ndarray) -> tuple[list, str]:
    """latctld in one trigger mode while bench-can-probe plays the frames at 100 Hz, until it
    has recorded `commands` STEERING_CMD (with POSE_HEADING, kernel stamps). The probe has the
    bus's sockets: the harness opens none."""
    from latctl.harness import LatctldOnVcan

    stamps = Path(f"/tmp/latctld-bench-{trigger}.csv")
    with LatctldOnVcan("vcan0", log=Path(f"/tmp/latctld-bench-{trigger}.log"), traj=TRAJ_NAME,
                       points=points, capacity=len(points),
                       vehicle=ROOT / "tables" / "sedan.toml", table=Path(table),
                       trigger=trigger, rate_hz=100, traj_stale_ms=0) as s:
        subprocess.run([str(ROOT / "build" / "bin" / "bench-can-probe"), "vcan0", str(frames),
                        str(FRAMES_PER_SAMPLE), str(int(PERIOD_S * 1e6)), str(stamps),
                        f"{POSE_HEADING_ID:#x},{STEERING_CMD_ID:#x}",
                        f"{STEERING_CMD_ID:#x}:{commands}"], check=True)
        log = s.stop(signal.SIGTERM, 10.0).log
    rows = np.loadtxt(stamps, delimiter=",", skiprows=1, dtype=np.int64, ndmin=2)
    events = [(int(i), int(t), bool(b & 1)) for i, t, b in rows]
    return events, log


def latencies(events: list) -> tuple[np.ndarray, int]:
    """In frame mode every POSE_HEADING runs exactly one cycle, which sends exactly one
    STEERING_CMD: the k-th command answers the k-th POSE_HEADING. Returns the delays (after the
    warm-up) and how many of those commands had ACTIVE = 1; refuses unequal counts (a lost
    frame would misalign the pairs)."""
    heading = [t for i, t, _ in events if i == POSE_HEADING_ID]
    cmds = [(t, a) for i, t, a in events if i == STEERING_CMD_ID]
    if len(heading) != len(cmds):
        raise SystemExit(f"e2e: {len(heading)} POSE_HEADING but {len(cmds)} STEERING_CMD")
    lat = [c - h for h, (c, _) in zip(heading, cmds)][WARMUP:]
    return np.array(lat, dtype=float), sum(a for _, a in cmds[WARMUP:])


def measure(args: argparse.Namespace) -> int:
    frames = Path(args.frames)
    samples = frames.stat().st_size // (FRAMES_PER_SAMPLE * CAN_FRAME.size)
    points = straight_points(SPEED * PERIOD_S * samples + 200.0)
    commands = args.cycles + WARMUP + 1
    frame_events, frame_log = run_daemon("frame", frames, args.table, commands, points)
    timer_events, timer_log = run_daemon("timer", frames, args.table, commands, points)
    lat, active = latencies(frame_events)
    cmd = np.array([s for i, s, _ in timer_events if i == STEERING_CMD_ID], dtype=float)
    intervals = np.diff(cmd)[WARMUP:]
    wake = [ln for ln in timer_log.splitlines() if "wake latency" in ln]
    cpu_flags = Path("/proc/cpuinfo").read_text()
    result = {
        "kernel": platform.release(),
        "in_vm": " hypervisor" in cpu_flags,
        "cycles": args.cycles,
        "latency_ns": lat.tolist(),
        "active_commands": active,
        "intervals_ns": intervals.tolist(),
        "daemon_wake": wake[-1] if wake else "",
        "frame_log_tail": frame_log.splitlines()[-5:],
        "timer_log_tail": timer_log.splitlines()[-5:],
    }
    Path(args.out).write_text(json.dumps(result))
    return 0


def report(args: argparse.Namespace) -> int:
    sys.path.insert(0, str(ROOT / "bench"))
    from report import table, write_fragment
    r = json.loads(Path(args.result).read_text())
    lat = np.array(r["latency_ns"]) / 1000.0
    dev = (np.array(r["intervals_ns"]) - PERIOD_S * 1e9) / 1000.0
    where = (f"in the qemu VM of build/bin/vcan-run (guest kernel {r['kernel']}, TCG software "
             "emulation: the figures include the emulator's overhead, a real CPU is faster)"
             if r["in_vm"] else f"natively (kernel {r['kernel']})")
    if len(lat) == 0 or len(dev) == 0:
        write_fragment("4-e2e", "## 4. End to end on vcan\n\nNo measurement: latctld sent no "
                       f"STEERING_CMD ({where}). Daemon log: {r['frame_log_tail']}")
        return 1
    q = lambda v, p: f"{np.percentile(v, p):.1f}"  # noqa: E731
    rows = [
        ["POSE_HEADING rx stamp → STEERING_CMD tx (frame trigger)", f"{len(lat):,}",
         q(lat, 50), q(lat, 99), f"{lat.max():.1f}"],
        ["timer period − 10 ms (STEERING_CMD tx stamps, timer trigger)", f"{len(dev):,}",
         q(dev, 50), q(dev, 99), f"{dev.max():.1f} (min {dev.min():.1f})"],
        ["|timer period − 10 ms|", f"{len(dev):,}", q(np.abs(dev), 50), q(np.abs(dev), 99),
         f"{np.abs(dev).max():.1f}"],
    ]
    missed = int(np.sum(dev > 0.5 * PERIOD_S * 1e6))
    text = "\n\n".join([
        "## 4. End to end on vcan",
        f"latctld, measured {where}. The vehicle side (bench/can_probe.c replaying frames encoded "
        "from the DBC at 100 Hz) and a sniffer socket with kernel receive stamps "
        "(SO_TIMESTAMPNS) run beside the daemon on vcan0; "
        f"the first {WARMUP} cycles of each run are left out; {r['active_commands']:,} of the "
        "frame-trigger commands had ACTIVE = 1. Microseconds:",
        table(["figure", "cycles", "p50", "p99", "max"], rows),
        f"Timer periods longer than 1.5 × 10 ms (a tick the daemon could not serve in time, "
        f"CYCLE_OVERRUN): {missed:,} of {len(dev):,}. The daemon's own wake-up latency after "
        f"each timer tick: `{r['daemon_wake']}`",
    ])
    write_fragment("4-e2e", text)
    return 0


def skipped(args: argparse.Namespace) -> int:
    sys.path.insert(0, str(ROOT / "bench"))
    from report import write_fragment
    write_fragment("4-e2e", f"## 4. End to end on vcan\n\nNot measured: {args.why}")
    return 0


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    sub = ap.add_subparsers(dest="cmd", required=True)
    f = sub.add_parser("frames")
    f.add_argument("--cycles", type=int, default=10000)
    f.add_argument("--out", required=True)
    m = sub.add_parser("measure")
    m.add_argument("--cycles", type=int, default=10000)
    m.add_argument("--frames", required=True)
    m.add_argument("--table", default=str(ROOT / "build" / "tables" / "sedan.bin"))
    m.add_argument("--out", required=True)
    sub.add_parser("report").add_argument("result")
    sub.add_parser("skipped").add_argument("why")
    args = ap.parse_args()
    if args.cmd == "frames":
        # twice what is asked: the timer run plays on until the daemon has sent enough
        # commands, and a tick it misses merges two periods into one
        Path(args.out).write_bytes(vehicle_frames(2 * args.cycles + WARMUP))
        return 0
    return {"measure": measure, "report": report, "skipped": skipped}[args.cmd](args)


if __name__ == "__main__":
    raise SystemExit(main())
