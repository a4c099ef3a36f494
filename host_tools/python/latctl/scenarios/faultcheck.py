"""The documented fault reaction, checked on a recorded run:
- never ACTIVE=1 in a cycle whose FAULTS has a (non-advisory) bit;
- no wild steering frame: consecutive STEERING_CMD angles differ by at most the rate limit
  (plus one LSB), and while ACTIVE=0 the angle is either held or the road-wheel angle the
  vehicle reported (STEERING_STATUS) in that cycle;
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


def check(sc: Scenario, rec: dict[str, np.ndarray], commands: list[tuple[int, float, bool]],
          max_rate_rad_s: float, notes: dict[str, object], dt_s: float) -> list[str]:
    """The failures; `commands` are every STEERING_CMD as (cycle, angle, active)."""
    fails: list[str] = []
    ans = np.flatnonzero(rec["answered"] > 0.5)
    active = rec["active"] > 0.5
    faults = rec["faults"].astype(np.int64)
    serious = faults & ~FAULT_TRAJ_INVALID
    both = ans[(active[ans]) & (serious[ans] != 0)]
    if len(both):
        fails.append(f"ACTIVE=1 with FAULTS 0x{int(serious[both[0]]):04x} at cycle {both[0]}")
    if len(commands) > 1:
        k = np.array([c[0] for c in commands])
        angle = np.array([c[1] for c in commands])
        on = np.array([c[2] for c in commands])
        step = np.abs(np.diff(angle))
        # frames of consecutive daemon cycles; in lock-step a cycle without an answer is one
        # the daemon never ran, so the allowance grows with the gap
        gap = np.maximum(np.diff(k), 1)
        # an inactive frame may jump to the road-wheel angle the vehicle reported (the EPS stuck,
        # or held by the driver, where the last command was not): it must not be applied
        wheel_now = rec["delta"][np.clip(k[1:], 0, len(rec["delta"]) - 1)]
        echo_jump = ~on[1:] & (np.abs(angle[1:] - wheel_now) <= 1.5 * STEER_LSB_RAD)
        wild = np.flatnonzero((step > max_rate_rad_s * dt_s * gap + 1.5 * STEER_LSB_RAD)
                              & ~echo_jump)
        if len(wild):
            fails.append(f"wild steering frame at cycle {k[wild[0] + 1]}: jump "
                         f"{step[wild[0]]:.4f} rad")
        idle = ~on[1:] & ~on[:-1]
        # the road-wheel angle of each command's cycle (the recording's row k); within the
        # wheel's own motion over one cycle of it (real time: the reply comes a little later)
        wheel = rec["delta"][np.clip(k[1:], 0, len(rec["delta"]) - 1)]
        echo = np.abs(angle[1:] - wheel) <= max_rate_rad_s * dt_s + 1.5 * STEER_LSB_RAD
        moved = np.flatnonzero(idle & (step > 1.5 * STEER_LSB_RAD) & ~echo)
        if len(moved):
            fails.append(f"STEER_ANGLE moved while ACTIVE=0 (neither held nor the measured "
                         f"angle) at cycle {k[moved[0] + 1]}")
    t = rec["t"]
    for w in sc.faults:
        first = int(np.searchsorted(t, w.first_s - 1e-9))
        last = int(np.searchsorted(t, w.last_s + 1e-9)) - 1
        cycles = np.arange(len(active))
        seen = np.flatnonzero((cycles >= first) & ((faults & w.fault_bits) != 0) & ~active
                              & (rec["answered"] > 0.5))
        tag = f"window {w.first_s:g}..{w.last_s:g} s"
        if not len(seen):
            fails.append(f"{tag}: fault bits 0x{w.fault_bits:04x} never shown")
            continue
        latency = int(seen[0] - first)
        notes[f"detect_cycles@{w.first_s:g}s"] = latency
        if w.active_until_detect and not active[first:seen[0]].all():
            fails.append(f"{tag}: stopped steering before the fault was due")
        if latency > w.detect_within_cycles:
            fails.append(f"{tag}: detected after {latency} cycles "
                         f"(budget {w.detect_within_cycles})")
        back = np.flatnonzero((cycles > last) & active)
        if not len(back):
            fails.append(f"{tag}: never ACTIVE again")
            continue
        recovery_s = float(t[back[0]] - t[last])
        notes[f"recover_s@{w.first_s:g}s"] = round(recovery_s, 3)
        if recovery_s > w.recover_within_s + 1e-9:
            fails.append(f"{tag}: ACTIVE again after {recovery_s:.2f} s "
                         f"(budget {w.recover_within_s:g} s)")
    if sc.expect_no_engage_bits:
        if active.any():
            fails.append(f"ACTIVE=1 at cycle {int(np.argmax(active))} (must never engage)")
        shown = ans[(faults[ans] & sc.expect_no_engage_bits) != 0]
        notes["cycles_with_expected_bit"] = int(len(shown))
        if len(shown) < len(ans):
            fails.append(f"FAULTS bit 0x{sc.expect_no_engage_bits:04x} missing in "
                         f"{len(ans) - len(shown)} of {len(ans)} status frames")
    return fails
