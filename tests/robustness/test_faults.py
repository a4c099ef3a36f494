"""Every fault latctld reports, provoked on vcan: its bit in LATCTL_STATUS, STEERING_CMD.ACTIVE=0
in the cycle the fault is due (platform/linux/daemon/README.md "Fault policy"), no wild steering frame
at any time (rig.OutputChecker), and re-engagement once the inputs are good again for the hold.

Lock-step (`--trigger frame`) wherever the fault does not need the wall clock, so the cycle a
fault must appear in is exact: index 0 below is the first sample with the injection. The
engage hold is 200 ms (20 samples) to keep the runs short; the hold itself is checked.
"""

from __future__ import annotations

import time
from dataclasses import dataclass

import can
import pytest

import rig
from latctl import traj_shm
from rig import FAULT, GOOD, STATE, Inject

HOLD_MS = 200
HOLD_CYCLES = HOLD_MS // 10


def assert_reengages(drive: rig.LockStep, bit: str, clear_by: int, limit: int = 80) -> None:
    """After the injection: `bit` gone within clear_by+1 good samples, then ACTIVE again after
    exactly the hold (counted from the first fault-free cycle)."""
    after = drive.run(limit)
    clear = rig.first(after, lambda c: c.faults & ~FAULT["TRAJ_INVALID"] == 0)
    assert clear is not None and clear <= clear_by, \
        f"{bit} still set {len(after)} samples after the inputs came back: " \
        f"{[rig.fault_names(c.faults) for c in after[:clear_by + 3]]}"
    active = rig.first(after, lambda c: c.active)
    assert active is not None, f"never ACTIVE again after {bit}"
    assert active - clear == HOLD_CYCLES, \
        f"re-engaged {active - clear} cycles after the first good one, hold is {HOLD_CYCLES}"
    assert all(c.state == STATE["READY"] for c in after[clear:active])


@dataclass(frozen=True)
class InputFault:
    bit: str
    inject: Inject
    samples: int     # how many samples carry the injection
    due: int         # index of the sample whose cycle must show the bit with ACTIVE=0
    clear_by: int    # good samples (index) by which the bit must be gone


FRAME_FAULTS = {
    # a stream missing for more than 3 cycle times: the 4th missing frame is the fault
    "speed-missing": InputFault("SPEED_TIMEOUT", Inject(drop=frozenset({"VEHICLE_SPEED"})), 6, 3, 0),
    "yaw-rate-missing": InputFault("YAW_RATE_TIMEOUT", Inject(drop=frozenset({"YAW_RATE"})), 6, 3, 0),
    # POSE_HEADING still closes each sample, but without its POSE_XY the pose is not updated
    "pose-xy-missing": InputFault("POSE_TIMEOUT", Inject(drop=frozenset({"POSE_XY"})), 6, 3, 0),
    "pose-halves-unpaired": InputFault("POSE_TIMEOUT", Inject(counter_offset={"POSE_HEADING": 8}), 6, 3, 0),
    # CHECKSUM_ERROR (YAW_RATE and POSE_HEADING), VX out of range, a frozen VEHICLE_SPEED
    # counter, the pose stopping in real time, a stale or killed trajectory and a corrupt
    # table are tests/hil/test_faults.py's (the emulator's fault scenarios); not repeated here
    "yaw-rate-below-range": InputFault("RANGE_ERROR", Inject(override={"YAW_RATE.YAW_RATE": -3.0}), 1, 0, 0),
    "short-dlc": InputFault("RANGE_ERROR", Inject(length={"POSE_XY": 6}), 1, 0, 0),
    # every frame one ahead (a lost frame each time): the score reaches 5 on the 5th; five good
    # frames bring it back to 0
    "counter-skips": InputFault("COUNTER_ERROR", Inject(skip=frozenset({"YAW_RATE"})), 6, 4, 4),
    # reverse: within the DBC range, refused by the core
    "reverse": InputFault("BAD_STATE", Inject(override={"VEHICLE_SPEED.VX": -2.0}), 3, 0, 0),
}


@pytest.mark.parametrize("case", FRAME_FAULTS, ids=FRAME_FAULTS)
def test_input_fault(session, case):
    f = FRAME_FAULTS[case]
    session.start()
    drive = session.drive
    drive.until_active()
    hit = drive.run(f.samples, f.inject)
    due = hit[f.due]
    assert due.has(f.bit), f"sample {f.due}: {rig.fault_names(due.faults)}, expected {f.bit}"
    assert not due.active and due.state == STATE["FAULT"]
    early = [rig.fault_names(c.faults) for c in hit[:f.due] if c.faults]
    assert not early, f"a fault before it was due: {early}"
    assert all(not c.active for c in hit[f.due:])
    assert_reengages(drive, f.bit, f.clear_by)


def test_duplicate_frames_are_discarded(session):
    """Each VEHICLE_SPEED sent twice with the same COUNTER, the copy claiming another speed: the
    copy is never used (trace vx), and one repeat per good frame does not fault the stream."""
    session.start()
    drive = session.drive
    drive.until_active()
    n0 = len(drive.cycles)
    hit = drive.run(30, Inject(duplicate={"VEHICLE_SPEED.VX": 15.0}))
    assert all(c.active and c.faults == 0 for c in hit), [rig.fault_names(c.faults) for c in hit]
    session.finish()
    vx = [row["vx"] for row in session.trace()[n0:n0 + 30]]
    assert len(vx) == 30 and all(abs(v - 10.0) < 1e-3 for v in vx), vx


def test_out_of_order_frame_is_not_used(session):
    """VEHICLE_SPEED of two consecutive samples swapped on the bus (COUNTER k+1 then k): the
    late, older frame must not replace the newer speed."""
    session.start()
    drive = session.drive
    drive.until_active()
    n0 = len(drive.cycles)
    drive.step(Inject(counter_offset={"VEHICLE_SPEED": 1}, override={"VEHICLE_SPEED.VX": 12.0}))
    drive.step(Inject(counter_offset={"VEHICLE_SPEED": -1}, override={"VEHICLE_SPEED.VX": 11.0}))
    drive.run(5)
    session.finish()
    vx = [row["vx"] for row in session.trace()[n0:n0 + 2]]
    assert vx[0] == pytest.approx(12.0, abs=1e-3)
    assert vx[1] != pytest.approx(11.0, abs=1e-3), "the stale (out-of-order) speed was used"


# ---- error frames: BUS_ERROR -------------------------------------------------------------------
CAN_ERR_CRTL, CAN_ERR_BUSOFF, CAN_ERR_RESTARTED = 0x004, 0x040, 0x100
CAN_ERR_CRTL_RX_PASSIVE, CAN_ERR_CRTL_ACTIVE = 0x10, 0x40


def error_frame(cls: int, ctrl: int = 0) -> can.Message:
    return can.Message(arbitration_id=cls, is_error_frame=True, is_extended_id=False,
                       data=bytes([0, ctrl, 0, 0, 0, 0, 0, 0]))


@pytest.mark.parametrize("degrade,recover", [
    (error_frame(CAN_ERR_BUSOFF), error_frame(CAN_ERR_RESTARTED)),
    (error_frame(CAN_ERR_CRTL, CAN_ERR_CRTL_RX_PASSIVE), error_frame(CAN_ERR_CRTL, CAN_ERR_CRTL_ACTIVE)),
], ids=["bus-off", "error-passive"])
def test_bus_error_frames(session, degrade, recover):
    """Error frames (as a CAN controller reports them; on vcan they are sent by hand): BUS_ERROR
    from the next cycle until the controller says it recovered."""
    session.start()
    drive = session.drive
    drive.until_active()
    session.bus.send(degrade)
    hit = drive.run(10)
    assert all(c.has("BUS_ERROR") and not c.active for c in hit), \
        [rig.fault_names(c.faults) for c in hit]
    session.bus.send(recover)
    assert_reengages(drive, "BUS_ERROR", 0)


# ---- trajectory faults -------------------------------------------------------------------------
STALE_MS = 300


def test_no_trajectory_until_published(session):
    session.start(publish=False)
    drive = session.drive
    waiting = drive.run(30)
    assert all(c.has("NO_TRAJ") and c.state == STATE["INIT"] and not c.active for c in waiting)
    session.traj.publish(rig.straight_points())
    assert_reengages(drive, "NO_TRAJ", 0)


def bad_trajectories():
    """Content the reader must refuse, as (why, local points)."""
    import numpy as np
    good = rig.straight_path().as_array().astype(np.float32)
    good[:, :2] -= good[0, :2]
    nan = good.copy()
    nan[10, 1] = np.nan
    inf_kappa = good.copy()
    inf_kappa[5, 3] = np.inf
    zero_seg = good.copy()
    zero_seg[7] = zero_seg[6]
    absurd_kappa = good.copy()
    absurd_kappa[3, 3] = 50.0
    return [("NaN y", nan), ("inf kappa", inf_kappa), ("zero-length segment", zero_seg),
            ("kappa 50 1/m", absurd_kappa), ("one point", good[:1]), ("no points", good[:0])]


def test_invalid_trajectory_keeps_last_good_until_stale(session):
    """A rejected publish is TRAJ_INVALID, advisory: steering goes on with the last good
    trajectory while it is fresh; once that is older than the stale age, TRAJ_STALE stops it.
    A good publish clears both."""
    session.start(traj_stale_ms=STALE_MS)
    drive = session.drive
    drive.until_active()
    for why, pts in bad_trajectories():
        session.traj.publish_raw(pts)
        cy = drive.step()
        assert cy.has("TRAJ_INVALID"), f"{why}: {rig.fault_names(cy.faults)}"
        assert cy.active, f"{why}: TRAJ_INVALID is advisory, but steering stopped"
    with open(traj_shm.shm_path(session.traj.name), "r+b") as f:
        f.write(b"XXXX")  # bad magic, then new content so that the sequence moves
    session.traj.publish(rig.straight_points())
    cy = drive.step()
    assert cy.has("TRAJ_INVALID") and cy.active, f"bad magic: {rig.fault_names(cy.faults)}"
    rest = drive.run(STALE_MS // 10)
    stale = rig.first(rest, lambda c: c.has("TRAJ_STALE"))
    assert stale is not None, "the last good trajectory never went stale"
    assert all(c.has("TRAJ_INVALID") for c in rest)
    assert not rest[stale].active and rest[stale].state == STATE["FAULT"]
    with open(traj_shm.shm_path(session.traj.name), "r+b") as f:
        f.write(traj_shm.MAGIC)
    session.traj.publish(rig.straight_points())
    assert_reengages(drive, "TRAJ_STALE", 0)
    log = session.finish().log
    for why in ("NONFINITE", "ZERO_SEGMENT", "BAD_KAPPA", "BAD_COUNT", "BAD_MAGIC"):
        assert f"rejected: {why}" in log, f"no rejection line naming {why}:\n{log}"


# ---- the gain table ----------------------------------------------------------------------------
def corrupt_tables(tmp_path):
    data = rig.TABLE_FILE.read_bytes()
    cases = {"truncated": data[: len(data) // 3], "not-a-table": b"# just text\n" * 40,
             "empty": b"", "header-only": data[:64]}
    out = {}
    for name, content in cases.items():
        p = tmp_path / f"{name}.bin"
        p.write_bytes(content)
        out[name] = p
    return out


def test_bad_table_at_start_exits_2_and_never_steers(tmp_path, traj_name):
    """TABLE_INVALID at start-up is the documented exit status 2 with one line about the table
    (the daemon never runs a cycle without a valid table, so the bit is never on the bus).
    The HIL fault scenario has a table with a flipped byte; these are other broken files."""
    for name, path in corrupt_tables(tmp_path).items():
        rig_dir = tmp_path / name
        rig_dir.mkdir()
        with rig.latctld(rig_dir, traj_name, points=rig.straight_points(),
                         extra=("--table", path), wait_start=False) as d:
            d.daemon.wait(30)
            rep = d.stop()
            assert rep.returncode == 2, f"{name}: exit {rep.returncode}\n{rep.log}"
            lines = rep.log.strip().splitlines()
            assert len(lines) == 1 and lines[0].startswith("latctld: table"), rep.log
            assert d.bus.recv(0.5) is None, f"{name}: a frame was sent by a daemon that " \
                "refused its table"


# ---- real time: the wall-clock faults ----------------------------------------------------------
class Realtime:
    """latctld in timer mode at 100 Hz with a real-time sender and an output recorder (each
    with a socket of its own, on a thread of its own: the harness opens none)."""

    def __init__(self, tmp_path, traj_name):
        self.recorder = rig.OutputRecorder()
        self.recorder.start()
        self.sender = rig.RealtimeSender(eps_from=self.recorder)
        self.sender.start()
        self.on_vcan = rig.latctld(tmp_path, traj_name, points=rig.straight_points(),
                                   rx_ids=None, trigger="timer").__enter__()
        self.daemon = self.on_vcan.daemon
        self.check = rig.OutputChecker()

    def wait_active(self, timeout_s: float = 20.0) -> None:
        deadline = time.monotonic() + timeout_s
        while time.monotonic() < deadline:
            raw = [r for r in self.recorder.raw[-20:] if r[1] == rig.STEERING.frame_id]
            if raw and raw[-1][2][2] & 0x01:
                return
            time.sleep(0.1)
        raise AssertionError(f"not ACTIVE in real time:\n{self.daemon.log()}")

    def finish(self) -> tuple[list[rig.Cycle], list[dict[str, float]]]:
        time.sleep(2.0)  # let it re-engage
        rep = self.daemon.stop()
        time.sleep(0.3)
        self.sender.stop()
        rec = self.recorder.stop()
        cycles = rec.cycles(self.check)
        assert rep.returncode == 0, rep.log
        final = [data for _, fid, data in rec.raw if fid == rig.STEERING.frame_id][-1]
        assert int(rig.STEERING.decode(final, decode_choices=False)["ACTIVE"]) == 0, \
            "the final STEERING_CMD must be ACTIVE=0"
        self.check.assert_clean()
        return cycles, self.on_vcan.trace_rows()

    def close(self) -> None:
        self.on_vcan.__exit__(None, None, None)
        self.sender.stop()
        self.recorder.stop()


@pytest.fixture
def realtime(tmp_path, traj_name):
    rt = Realtime(tmp_path, traj_name)
    yield rt
    rt.close()


def test_cycle_overrun_sigstop(realtime):
    """The daemon is stopped (SIGSTOP) for 150 ms in timer mode: the first tick after SIGCONT
    finds missed expiries — CYCLE_OVERRUN in that very cycle, ACTIVE=0 — then it re-engages."""
    rt = realtime
    rt.wait_active()
    stopped_s = rig.pause_process(rt.daemon.pid, 0.15)
    cycles, trace = rt.finish()
    gaps = [i for i in range(1, len(trace)) if trace[i]["time_s"] - trace[i - 1]["time_s"] >
            0.1]
    assert gaps, f"no gap of the {stopped_s:.3f} s stop in the trace"
    row = trace[gaps[0]]
    assert int(row["faults"]) & FAULT["CYCLE_OVERRUN"] and int(row["state"]) == STATE["FAULT"]
    # on the bus: the first status after a silence of the stop's length says so, ACTIVE=0
    silence = [i for i in range(1, len(cycles)) if cycles[i].t_s - cycles[i - 1].t_s > 0.1]
    assert silence, "no silence on the bus during the stop"
    # the stop may land between a cycle's computation and its frames: those come first after
    # the silence, and the first cycle started after SIGCONT is the one with CYCLE_OVERRUN
    resumed = rig.first(cycles, lambda c: c.has("CYCLE_OVERRUN"), silence[0])
    assert resumed is not None and resumed - silence[0] <= 1, "no CYCLE_OVERRUN right after the stop"
    assert not cycles[resumed].active
    assert rig.first(cycles, lambda c: c.active, resumed) is not None, "never re-engaged"


def test_interface_down_bus_and_tx_error(realtime):
    """vcan0 taken down for 300 ms: the socket reports ENETDOWN (BUS_ERROR, to the receive or
    to a send, whichever comes first) and the frames cannot be sent (TX_ERROR) — the trace shows both while down; the first status frame after the
    interface is back carries TX_ERROR with ACTIVE=0; then it re-engages."""
    rt = realtime
    rt.wait_active()
    rig.ip_link("down")
    time.sleep(0.3)
    rig.ip_link("up")
    rt.check.frames_may_be_lost = True
    cycles, trace = rt.finish()
    assert 1 <= rt.check.counter_gaps <= 4, f"{rt.check.counter_gaps} COUNTER gaps for one outage"
    down_rows = [r for r in trace if int(r["faults"]) & FAULT["TX_ERROR"]]
    assert down_rows, "TX_ERROR never in the trace"
    assert any(int(r["faults"]) & FAULT["BUS_ERROR"] for r in trace), "BUS_ERROR never traced"
    silence = [i for i in range(1, len(cycles)) if cycles[i].t_s - cycles[i - 1].t_s > 0.2]
    assert silence, "no silence on the bus while the interface was down"
    back = cycles[silence[0]]
    assert back.has("TX_ERROR") and not back.active, rig.fault_names(back.faults)
    assert rig.first(cycles, lambda c: c.active, silence[0]) is not None, "never re-engaged"
