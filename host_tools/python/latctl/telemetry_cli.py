"""latctl-telemetry: watch a running latctld's LCM telemetry live, or summarise a recorded log.

latctld --lcm URL publishes LATCTL_CYCLE (every cycle) and LATCTL_TRAJ (trajectory events);
the types are platform/linux/telemetry/*.lcm, generated for Python at build time.
"""
from __future__ import annotations

import argparse
import math
import sys

import lcm

from .lcmtypes.latctl_lcm import cycle_t, traj_event_t

STATES = {0: "INIT", 1: "READY", 2: "ACTIVE", 3: "FAULT"}
TRAJ_KINDS = {traj_event_t.ACCEPTED: "accepted", traj_event_t.REJECTED: "rejected",
              traj_event_t.STALE: "stale"}
EXAMPLES = """examples:
  # inside the vcan VM or on the car (multicast stays on the host with ttl=0):
  latctld --lcm 'udpm://239.255.76.67:7667?ttl=0' ... &
  latctl-telemetry watch 'udpm://239.255.76.67:7667?ttl=0' --every 10
  # a recorded log (latctld --lcm 'file:///tmp/run.lcmlog?mode=w', or lcm-logger):
  latctl-telemetry summary /tmp/run.lcmlog
"""


def cycle_line(c: cycle_t) -> str:
    return (f"{c.cycle:7d} {STATES.get(c.state, '?'):6s} faults=0x{c.faults & 0xFFFF:04X} "
            f"vx={c.vx_m_s:6.2f} e_d={c.e[0]:+.3f} e_phi={c.e[2]:+.4f} k_r={c.k_r_1_m:+.4f} "
            f"delta={c.delta_rad:+.4f} ff={c.delta_ff_rad:+.4f} idx={c.match_index} "
            f"{c.compute_ns / 1000:.0f}us")


def traj_line(e: traj_event_t) -> str:
    why = f" ({e.reason})" if e.reason else ""
    return f"trajectory seq {e.seq} {TRAJ_KINDS.get(e.kind, '?')}, {e.count} points{why}"


def watch(url: str, every: int) -> int:
    lc = lcm.LCM(url)

    def on_cycle(_channel: str, data: bytes) -> None:
        c = cycle_t.decode(data)
        if c.cycle % every == 0 or c.state == 3:
            print(cycle_line(c), flush=True)

    lc.subscribe("LATCTL_CYCLE", on_cycle)
    lc.subscribe("LATCTL_TRAJ", lambda _ch, d: print(traj_line(traj_event_t.decode(d)), flush=True))
    try:
        while True:
            lc.handle()
    except KeyboardInterrupt:
        return 0


def summary(path: str) -> int:
    cycles: list[cycle_t] = []
    accepted = 0
    try:
        log = lcm.EventLog(path, "r")
    except OSError as e:
        print(f"latctl-telemetry: {path}: {e.strerror}", file=sys.stderr)
        return 2
    for ev in log:
        if ev.channel == "LATCTL_CYCLE":
            cycles.append(cycle_t.decode(ev.data))
        elif ev.channel == "LATCTL_TRAJ":
            e = traj_event_t.decode(ev.data)
            if e.kind == traj_event_t.ACCEPTED:
                accepted += 1  # the planner's heartbeat republishes: count, don't list
            else:
                print(traj_line(e))
    print(f"trajectory snapshots accepted: {accepted}")
    if not cycles:
        print(f"{path}: no LATCTL_CYCLE records", file=sys.stderr)
        return 2
    active = [c for c in cycles if c.active]
    states = {name: sum(1 for c in cycles if c.state == s) for s, name in STATES.items()}
    print(f"{len(cycles)} cycles: " + ", ".join(f"{n} {k}" for k, n in states.items() if n))
    if active:
        e_d = [abs(c.e[0]) for c in active]
        rms = math.sqrt(sum(x * x for x in e_d) / len(e_d))
        print(f"while ACTIVE: max |e_d| {max(e_d):.3f} m, RMS e_d {rms:.3f} m, "
              f"max |e_phi| {max(abs(c.e[2]) for c in active):.4f} rad, "
              f"max |delta| {max(abs(c.delta_rad) for c in active):.4f} rad")
    comp = sorted(c.compute_ns for c in cycles)
    print(f"cycle compute time: median {comp[len(comp) // 2] / 1000:.0f} us, "
          f"max {comp[-1] / 1000:.0f} us")
    faults = 0
    for c in cycles:
        faults |= c.faults
    print(f"fault bits seen: 0x{faults & 0xFFFF:04X}")
    return 0


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(prog="latctl-telemetry", description=__doc__, epilog=EXAMPLES,
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    sub = ap.add_subparsers(dest="cmd", required=True)
    w = sub.add_parser("watch", help="print cycles live from an LCM URL")
    w.add_argument("url")
    w.add_argument("--every", type=int, default=10, help="print every Nth cycle (and every FAULT)")
    s = sub.add_parser("summary", help="figures of a recorded LCM log")
    s.add_argument("log")
    a = ap.parse_args(argv)
    if a.cmd == "watch":
        return watch(a.url, max(1, a.every))
    return summary(a.log)


if __name__ == "__main__":
    sys.exit(main())
