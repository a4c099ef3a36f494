"""The robustness rig: latctld on vcan0 through the project's harness (latctl.harness), a small
input-frame sender of its own (cantools packs from dbc/latctl.dbc, latctl.can_checksum seals;
independent of the emulator), and the checks every output frame must pass.

Runs inside `build/bin/vcan-run` (real vcan in the VM). Two ways to drive the daemon:
  * lock-step (`--trigger frame`): one sample of four frames in, the cycle's STEERING_CMD and
    LATCTL_STATUS back. Deterministic whatever the VM's speed, so a fault's cycle is exact.
  * real time (`--trigger timer`): `RealtimeSender` sends one sample every 10 ms from a thread,
    an `OutputRecorder` thread keeps every output frame; for faults that need the wall clock
    (cycle overrun, interface down).
"""

from __future__ import annotations

import math
import os
import signal
import subprocess
import threading
import time
from dataclasses import dataclass, field
from pathlib import Path

import can
import cantools

from latctl import can_checksum, paths, vehicle
from latctl.harness import LatctldOnVcan, open_bus

REPO = Path(__file__).resolve().parents[2]
VEHICLE_FILE = REPO / "tables" / "sedan.toml"
TABLE_FILE = REPO / "tables" / "sedan.bin"
DBC = cantools.database.load_file(str(REPO / "dbc" / "latctl.dbc"))
VEHICLE = vehicle.load(VEHICLE_FILE)

IFACE = "vcan0"
CYCLE_S = 0.01
INPUTS = ("VEHICLE_SPEED", "YAW_RATE", "STEERING_STATUS", "ADAS_REQUEST", "POSE_XY",
          "POSE_HEADING")
STEERING = DBC.get_message_by_name("STEERING_CMD")
STATUS = DBC.get_message_by_name("LATCTL_STATUS")
OUTPUT_IDS = (STEERING.frame_id, STATUS.frame_id)

# fault name -> bit mask, from the DBC's VAL_ table of LATCTL_STATUS.FAULTS (the CAN contract)
FAULT = {str(name): int(value) for value, name in STATUS.get_signal_by_name("FAULTS").choices.items()}
STATE = {str(name): int(value) for value, name in STATUS.get_signal_by_name("STATE").choices.items()}
ADVISORY = FAULT["TRAJ_INVALID"]  # reported, does not stop steering (firmware/app/faults.h)

# One STEER_ANGLE quantum (DBC factor): two commands this close are the same angle.
STEER_LSB = STEERING.get_signal_by_name("STEER_ANGLE").scale


def fault_names(mask: int) -> str:
    return "|".join(n for n, b in FAULT.items() if mask & b) or "none"


# ---- input frames ------------------------------------------------------------------------------
@dataclass
class Pose:
    """What the sender says about the car: map-frame pose and body velocities (SI)."""

    x: float = 0.0
    y: float = 0.3
    heading: float = 0.0
    vx: float = 10.0
    vy: float = 0.0
    yaw_rate: float = 0.0
    wheel: float = 0.0      # STEERING_STATUS.ROAD_WHEEL_ANGLE (an ideal EPS: the last command)
    engage: int = 1         # ADAS_REQUEST.ENGAGE

    def signals(self) -> dict[str, dict[str, float]]:
        return {"VEHICLE_SPEED": {"VX": self.vx, "VY": self.vy},
                "YAW_RATE": {"YAW_RATE": self.yaw_rate},
                "STEERING_STATUS": {"ROAD_WHEEL_ANGLE": self.wheel, "DRIVER_TORQUE": 0.0,
                                    "EPS_STATE": 2},
                "ADAS_REQUEST": {"ENGAGE": self.engage},
                "POSE_XY": {"X": self.x, "Y": self.y},
                "POSE_HEADING": {"HEADING": self.heading}}


@dataclass(frozen=True)
class Inject:
    """What is wrong with one sample (message names as in the DBC)."""

    drop: frozenset[str] = frozenset()
    bad_crc: frozenset[str] = frozenset()
    counter_offset: dict[str, int] = field(default_factory=dict)  # added to the right COUNTER
    override: dict[str, float] = field(default_factory=dict)    # "MSG.SIGNAL" -> value sent
    length: dict[str, int] = field(default_factory=dict)        # DLC sent instead of 8
    duplicate: dict[str, float] = field(default_factory=dict)   # "MSG.SIGNAL": resend, same COUNTER
    freeze: frozenset[str] = frozenset()   # streams whose COUNTER repeats the previous frame's
    skip: frozenset[str] = frozenset()     # streams whose COUNTER jumps by 2 (a frame lost)


GOOD = Inject()


def encode(name: str, sig: dict[str, float], counter: int, bad_crc: bool = False) -> bytes:
    """A sealed frame payload; values outside the DBC range are encoded as asked (strict off)."""
    msg = DBC.get_message_by_name(name)
    raw = bytearray(msg.encode({**sig, "COUNTER": counter, "CHECKSUM": 0}, strict=False))
    data = can_checksum.seal(msg.frame_id, bytes(raw))
    if bad_crc:
        data = data[:7] + bytes([data[7] ^ 0x5A])
    return data


class InputSender:
    """Builds each sample's six frames with per-stream counters (the pose halves share one)."""

    def __init__(self) -> None:
        self.counter = {"VEHICLE_SPEED": 0, "YAW_RATE": 0, "STEERING_STATUS": 0,
                        "ADAS_REQUEST": 0, "POSE": 0}

    @staticmethod
    def stream(name: str) -> str:
        return "POSE" if name.startswith("POSE") else name

    def sample(self, pose: Pose, inj: Inject = GOOD) -> list[can.Message]:
        sigs = pose.signals()
        for key, value in inj.override.items():
            name, sig = key.split(".")
            sigs[name][sig] = value
        out = []
        for s in inj.skip:
            self.counter[s] = can_checksum.next_counter(self.counter[s])
        for s in inj.freeze:
            self.counter[s] = (self.counter[s] - 1) % can_checksum.COUNTER_MODULUS
        for name in INPUTS:
            c = (self.counter[self.stream(name)] + inj.counter_offset.get(name, 0)) % \
                can_checksum.COUNTER_MODULUS
            if name not in inj.drop:
                data = encode(name, sigs[name], c, name in inj.bad_crc)
                data = data[:inj.length.get(name, 8)]
                out.append(self.message(name, data))
                for key, value in inj.duplicate.items():
                    dname, sig = key.split(".")
                    if dname == name:
                        out.append(self.message(name, encode(name, {**sigs[name], sig: value}, c)))
        for s in self.counter:  # a dropped frame is a lost frame: its counter value is used up
            self.counter[s] = can_checksum.next_counter(self.counter[s])
        return out

    @staticmethod
    def message(name: str, data: bytes) -> can.Message:
        return can.Message(arbitration_id=DBC.get_message_by_name(name).frame_id, data=data,
                           is_extended_id=False)


# ---- output frames -----------------------------------------------------------------------------
@dataclass
class Cycle:
    """One cycle's two output frames, decoded by cantools."""

    steer: dict[str, float]
    status: dict[str, float]
    t_s: float = 0.0   # kernel receive time of the status frame

    @property
    def active(self) -> bool:
        return int(self.steer["ACTIVE"]) == 1

    @property
    def faults(self) -> int:
        return int(self.status["FAULTS"])

    @property
    def state(self) -> int:
        return int(self.status["STATE"])

    def has(self, name: str) -> bool:
        return bool(self.faults & FAULT[name])


class OutputChecker:
    """Every output frame: CRC, counter +1 mod 16, and the steering contract of the DBC and
    faults.h — ACTIVE exactly in state ACTIVE, never with a blocking fault, |angle| within the
    vehicle's max_steer, while inactive near the last commanded angle (the echoed wheel), and between active
    cycles no step beyond max_steer_rate·dt (one quantum of slack). Problems are collected
    as text, so one assert shows them all."""

    def __init__(self) -> None:
        self.last_counter: dict[int, int] = {}
        self.held = 0.0
        self.prev_active = False
        self.problems: list[str] = []
        self.frames = 0
        # while latctld cannot send (interface down) its COUNTER still advances per cycle: the
        # receiver sees the lost frames as a gap, counted here instead of being a problem
        self.frames_may_be_lost = False
        self.counter_gaps = 0

    def frame(self, frame_id: int, data: bytes) -> dict[str, float]:
        self.frames += 1
        if not can_checksum.checksum_ok(frame_id, data):
            self.problems.append(f"{frame_id:#x} {data.hex()}: bad CHECKSUM")
        sig = DBC.decode_message(frame_id, data, decode_choices=False, scaling=True)
        c = int(sig["COUNTER"])
        last = self.last_counter.get(frame_id)
        if last is not None and c != can_checksum.next_counter(last):
            if self.frames_may_be_lost:
                self.counter_gaps += 1
            else:
                self.problems.append(f"{frame_id:#x}: COUNTER {last} -> {c}")
        self.last_counter[frame_id] = c
        return sig

    def cycle(self, cy: Cycle) -> None:
        angle = float(cy.steer["STEER_ANGLE"])
        blocking = cy.faults & ~ADVISORY
        where = f"cycle t={cy.t_s:.3f} state={cy.state} faults={fault_names(cy.faults)}"
        if cy.active != (cy.state == STATE["ACTIVE"]):
            self.problems.append(f"{where}: ACTIVE={int(cy.active)} in state {cy.state}")
        if cy.active and blocking:
            self.problems.append(f"{where}: ACTIVE=1 with a fault")
        if abs(angle) > VEHICLE.max_steer + STEER_LSB:
            self.problems.append(f"{where}: |STEER_ANGLE| {angle} beyond max_steer")
        # inactive, STEER_ANGLE echoes the measured wheel angle; the rig's ideal EPS reports a
        # recent command (in real time one or two cycles old): within two rate steps of the
        # last active angle, never a fresh computation
        if not cy.active and \
                abs(angle - self.held) > 2 * VEHICLE.max_steer_rate * CYCLE_S + STEER_LSB / 2:
            self.problems.append(f"{where}: inactive STEER_ANGLE {angle} far from held {self.held}")
        if cy.active and self.prev_active and \
                abs(angle - self.held) > VEHICLE.max_steer_rate * CYCLE_S + 1.5 * STEER_LSB:
            self.problems.append(f"{where}: steering step {self.held} -> {angle}")
        if cy.active:
            self.held = angle
        self.prev_active = cy.active

    def assert_clean(self) -> None:
        assert self.frames > 0, "no output frame at all"
        assert not self.problems, "\n".join(self.problems[:20])


# ---- trajectory and daemon --------------------------------------------------------------------
def straight_path() -> paths.Path2D:
    """200 m along +x starting 20 m behind the origin: the sender's car drives along it."""
    return paths.straight(length=200.0, ds=0.5).moved(-20.0, 0.0)


def straight_points():
    return straight_path().as_array()


def latctld(workdir: Path, traj: str, *, points=None, rx_ids=OUTPUT_IDS, trigger: str = "frame",
            engage_hold_ms: int = 200, traj_stale_ms: int = 0, trace: bool = True,
            extra: tuple = (), wait_start: bool = True) -> LatctldOnVcan:
    """The harness on IFACE with the rig's defaults: log (workdir/latctld.log) and per-cycle
    trace (workdir/trace.csv), the trajectory `traj` published with `points` if given, a
    socket receiving latctld's outputs (rx_ids=None: none)."""
    return LatctldOnVcan(IFACE, log=workdir / "latctld.log", traj=traj, points=points,
                         rx_ids=rx_ids, wait_start=wait_start, cwd=REPO, trigger=trigger,
                         engage_hold_ms=engage_hold_ms, traj_stale_ms=traj_stale_ms,
                         trace=workdir / "trace.csv" if trace else None, extra=extra)


# ---- lock-step driving -------------------------------------------------------------------------
class LockStep:
    """One sample in, its cycle out: the sender's car drives along +x at pose.vx, 0.3 m left
    of the straight trajectory (so the controller commands a non-zero angle)."""

    def __init__(self, bus: can.BusABC) -> None:
        self.bus = bus
        self.sender = InputSender()
        self.check = OutputChecker()
        self.pose = Pose()
        self.cycles: list[Cycle] = []

    def step(self, inj: Inject = GOOD, timeout_s: float = 10.0) -> Cycle | None:
        """Send one sample; return its cycle (None when no POSE_HEADING closed a sample)."""
        frames = self.sender.sample(self.pose, inj)
        self.pose.x += self.pose.vx * CYCLE_S
        for m in frames:
            self.bus.send(m)
        if "POSE_HEADING" in inj.drop:
            return None
        got: dict[int, dict[str, float]] = {}
        t = 0.0
        deadline = time.monotonic() + timeout_s
        while len(got) < 2:
            m = self.bus.recv(max(0.0, deadline - time.monotonic()))
            assert m is not None, f"no reply to sample {len(self.cycles)} within {timeout_s} s"
            got[m.arbitration_id] = self.check.frame(m.arbitration_id, bytes(m.data))
            t = m.timestamp
        cy = Cycle(got[STEERING.frame_id], got[STATUS.frame_id], t)
        self.check.cycle(cy)
        self.cycles.append(cy)
        if cy.active:  # the ideal EPS: the wheel is where it was told
            self.pose.wheel = float(cy.steer["STEER_ANGLE"])
        return cy

    def run(self, n: int, inj: Inject = GOOD) -> list[Cycle]:
        return [c for c in (self.step(inj) for _ in range(n)) if c is not None]

    def until_active(self, limit: int = 200) -> int:
        """Good samples until the daemon steers; returns how many it took."""
        for i in range(limit):
            if self.step().active:
                return i + 1
        raise AssertionError(f"not ACTIVE after {limit} good samples: "
                             f"{fault_names(self.cycles[-1].faults)}")


# ---- real-time driving -------------------------------------------------------------------------
class RealtimeSender(threading.Thread):
    """A sample every CYCLE_S on the wall clock, from pre-encoded frames (the car sits still at
    one pose, vx as given: the daemon only sees fresh, good frames). `pause` stops sending.
    With `eps_from` (an OutputRecorder) the STEERING_STATUS reports the last STEER_ANGLE that
    recorder saw as the road-wheel angle (an ideal EPS), resealed every tick."""

    def __init__(self, pose: Pose | None = None, realtime_priority: int = 0,
                 eps_from: "OutputRecorder | None" = None) -> None:
        super().__init__(daemon=True)
        self.pose = pose or Pose()
        self.priority = realtime_priority
        self.bus = open_bus(IFACE, None)
        sigs = self.pose.signals()
        self.frames = [[InputSender.message(n, encode(n, sigs[n], c)) for n in INPUTS]
                       for c in range(16)]
        self.eps_from = eps_from
        self.running = threading.Event()
        self.running.set()
        self.quit = threading.Event()
        self.late_ticks = 0
        self.send_errors = 0
        self.sent = 0

    def run(self) -> None:
        if self.priority:  # this thread only (Linux: pid 0 is the calling thread)
            os.sched_setscheduler(0, os.SCHED_FIFO, os.sched_param(self.priority))
        t0 = time.monotonic()
        k = 0
        while not self.quit.is_set():
            k += 1
            wait = t0 + k * CYCLE_S - time.monotonic()
            if wait > 0:
                time.sleep(wait)
            elif wait < -CYCLE_S:
                self.late_ticks += 1
            if self.running.is_set():
                for m in self.frames[k % 16]:
                    m = self._with_wheel(m)
                    try:
                        self.bus.send(m)
                        self.sent += 1
                    except can.CanError:
                        self.send_errors += 1  # e.g. the interface is down: a lost frame

    def _with_wheel(self, m: can.Message) -> can.Message:
        angle = self.eps_from.last_angle_bytes if self.eps_from is not None else None
        if angle is None or m.arbitration_id != DBC.get_message_by_name("STEERING_STATUS").frame_id:
            return m
        data = can_checksum.seal(m.arbitration_id, angle + bytes(m.data)[2:])
        return can.Message(arbitration_id=m.arbitration_id, data=data, is_extended_id=False)

    def stop(self) -> None:
        self.quit.set()
        self.join(10.0)
        self.bus.shutdown()


class OutputRecorder(threading.Thread):
    """Keeps every STEERING_CMD / LATCTL_STATUS with its kernel time, pairs them into cycles."""

    def __init__(self) -> None:
        super().__init__(daemon=True)
        self.bus = open_bus(IFACE, OUTPUT_IDS)
        self.raw: list[tuple[float, int, bytes]] = []
        self.last_angle_bytes: bytes | None = None  # STEER_ANGLE of the last STEERING_CMD
        self.quit = threading.Event()

    def run(self) -> None:
        while not self.quit.is_set():
            try:
                m = self.bus.recv(0.2)
            except can.CanError:
                time.sleep(0.05)  # the interface is down
                continue
            if m is not None:
                self.raw.append((m.timestamp, m.arbitration_id, bytes(m.data)))
                if m.arbitration_id == STEERING.frame_id:
                    self.last_angle_bytes = bytes(m.data[0:2])

    def stop(self) -> "OutputRecorder":
        self.quit.set()
        self.join(10.0)
        self.bus.shutdown()
        return self

    def cycles(self, check: OutputChecker) -> list[Cycle]:
        out: list[Cycle] = []
        steer = None
        for t, fid, data in self.raw:
            sig = check.frame(fid, data)
            if fid == STEERING.frame_id:
                steer = sig
            elif steer is not None:
                out.append(Cycle(steer, sig, t))
                check.cycle(out[-1])
                steer = None
        return out


def ip_link(state: str) -> None:
    subprocess.run(["ip", "link", "set", IFACE, state], check=True)


def pause_process(pid: int, seconds: float) -> float:
    """SIGSTOP, sleep, SIGCONT; returns how long it really stayed stopped."""
    t0 = time.monotonic()
    os.kill(pid, signal.SIGSTOP)
    time.sleep(seconds)
    os.kill(pid, signal.SIGCONT)
    return time.monotonic() - t0


def first(cycles: list[Cycle], pred, start: int = 0) -> int | None:
    return next((i for i in range(start, len(cycles)) if pred(cycles[i])), None)


def isclose(a: float, b: float) -> bool:
    return math.isclose(a, b, abs_tol=STEER_LSB)


class ReactionProbe(threading.Thread):
    """Lock-step's cycle deadline, seen from the bus: for every POSE_HEADING (which runs a cycle)
    the time until latctld's STEERING_CMD, both stamped by the kernel on this probe's own
    socket. A cycle is late when its command comes more than one cycle time after the sample."""

    def __init__(self) -> None:
        super().__init__(daemon=True)
        heading = DBC.get_message_by_name("POSE_HEADING").frame_id
        self.ids = (heading, STEERING.frame_id)
        self.bus = open_bus(IFACE, self.ids)
        self.latency_s: list[float] = []
        self.quit = threading.Event()

    def run(self) -> None:
        pending = None
        while not self.quit.is_set():
            m = self.bus.recv(0.2)
            # python-can sets the kernel filter after bind: foreign frames can slip in first
            if m is None or m.is_extended_id or m.is_remote_frame or m.is_error_frame:
                continue
            if m.arbitration_id == self.ids[0]:
                pending = m.timestamp
            elif m.arbitration_id == self.ids[1] and pending is not None:
                self.latency_s.append(m.timestamp - pending)
                pending = None

    def __enter__(self) -> "ReactionProbe":
        self.start()
        return self

    def __exit__(self, *exc) -> None:
        time.sleep(0.3)
        self.quit.set()
        self.join(10.0)
        self.bus.shutdown()

    def figures(self, lo: int = 0, hi: int | None = None) -> dict[str, float]:
        lat = sorted(self.latency_s[lo:hi])
        assert lat, "no cycle seen by the reaction probe"
        return {"cycles": len(lat), "median_ms": round(lat[len(lat) // 2] * 1e3, 3),
                "p99_ms": round(lat[min(len(lat) - 1, int(0.99 * len(lat)))] * 1e3, 3),
                "max_ms": round(lat[-1] * 1e3, 3),
                "late": sum(1 for x in lat if x > CYCLE_S)}
