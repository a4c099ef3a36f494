"""The documented fault reaction, checked on a recorded run:
- never ACTIVE=1 in a cycle whose FAULTS has a (non-advisory) bit;
- no wild steering frame: consecutive STEERING_CMD angles differ by at most the rate limit
  (plus one LSB), and while ACTIVE=0 the angle is held;
- each injected window is seen: ACTIVE=0 with one of its fault bits within its detection
  budget, and ACTIVE=1 again within its recovery budget after the inputs are good;
- a scenario that must never engage (an invalid table) is never ACTIVE and shows its bit.
"""
from __future__ import annotations

import numpy as np

from .base import Scenario

FAULT_TRAJ_INVALID = 1 << 7      # advisory (the last good trajectory is still in use)
STEER_LSB_RAD = 1e-4             # STEER_ANGLE resolution in the DBC
STATE_INIT = 0


def check(sc: Scenario, rec: dict[str, np.ndarray], max_rate_rad_s: float,
          notes: dict[str, object], dt_s: float = 0.01) -> list[str]:
    fails: list[str] = []
    ans = np.flatnonzero(rec["answered"] > 0.5)
    active = rec["active"] > 0.5
    faults = rec["faults"].astype(np.int64)
    serious = faults & ~FAULT_TRAJ_INVALID
    both = ans[(active[ans]) & (serious[ans] != 0)]
    if len(both):
        fails.append(f"ACTIVE=1 with FAULTS 0x{int(serious[both[0]]):04x} at cycle {both[0]}")
    cmd = rec["delta_cmd"]
    if len(ans) > 1:
        gap = np.diff(ans)
        step = np.abs(np.diff(cmd[ans]))
        wild = np.flatnonzero(step > max_rate_rad_s * dt_s * gap + 1.5 * STEER_LSB_RAD)
        if len(wild):
            k = ans[wild[0] + 1]
            fails.append(f"wild steering frame at cycle {k}: jump {step[wild[0]]:.4f} rad")
        idle = (~active[ans[1:]]) & (~active[ans[:-1]])
        moved = np.flatnonzero(idle & (step > 1.5 * STEER_LSB_RAD))
        if len(moved):
            fails.append(f"STEER_ANGLE moved while ACTIVE=0 at cycle {ans[moved[0] + 1]}")
    for w in sc.faults:
        cycles = np.arange(len(active))
        seen = np.flatnonzero((cycles >= w.first) & ((faults & w.fault_bits) != 0) & ~active
                              & (rec["answered"] > 0.5))
        if not len(seen):
            fails.append(f"window {w.first}..{w.last}: fault bits 0x{w.fault_bits:04x} never shown")
            continue
        latency = int(seen[0] - w.first)
        if w.active_until_detect and not active[w.first:seen[0]].all():
            fails.append(f"window {w.first}..{w.last}: stopped steering before the fault was due")
        notes[f"detect_cycles@{w.first}"] = latency
        if latency > w.detect_within_cycles:
            fails.append(f"window {w.first}..{w.last}: detected after {latency} cycles "
                         f"(budget {w.detect_within_cycles})")
        back = np.flatnonzero((cycles > w.last) & active)
        if not len(back):
            fails.append(f"window {w.first}..{w.last}: never ACTIVE again")
            continue
        recovery = int(back[0] - w.last)
        notes[f"recover_cycles@{w.first}"] = recovery
        if recovery > w.recover_within_cycles:
            fails.append(f"window {w.first}..{w.last}: ACTIVE again after {recovery} cycles "
                         f"(budget {w.recover_within_cycles})")
    if sc.expect_no_engage_bits:
        if active.any():
            fails.append(f"ACTIVE=1 at cycle {int(np.argmax(active))} (must never engage)")
        shown = ans[(faults[ans] & sc.expect_no_engage_bits) != 0]
        notes["cycles_with_expected_bit"] = int(len(shown))
        if len(shown) < len(ans):
            fails.append(f"FAULTS bit 0x{sc.expect_no_engage_bits:04x} missing in "
                         f"{len(ans) - len(shown)} of {len(ans)} status frames")
    return fails
