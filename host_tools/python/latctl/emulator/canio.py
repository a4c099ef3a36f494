"""The emulator's CAN side: python-can on SocketCAN, frames packed and checked with cantools
from dbc/latctl.dbc, counters and CRC-8/SAE-J1850 as the DBC describes them.

Sent (VEHICLE → LATCTL), once per cycle in this order: VEHICLE_SPEED, YAW_RATE,
STEERING_STATUS (the EPS's road-wheel angle, the driver's torque, EPS_STATE), ADAS_REQUEST
(ENGAGE), POSE_XY, POSE_HEADING (the last closes the sample; both pose halves carry the same
COUNTER). Received: STEERING_CMD, LATCTL_STATUS and LATCTL_ENGAGE_STATUS, each checked for its
CRC and counter sequence so the harness also verifies what latctld sends.

Faults are injected per cycle with an `Injection`: frames left out, a wrong checksum, a counter
that does not advance, a signal value replaced (possibly outside its DBC range).
"""
from __future__ import annotations

import time
from dataclasses import dataclass, field
from pathlib import Path

import can
import cantools

from ..can_checksum import frame_checksum
from ..harness.bus import open_bus, rx_filters
from ..tree import repo_root
from .sensors import Measurement

INPUTS = ("VEHICLE_SPEED", "YAW_RATE", "STEERING_STATUS", "ADAS_REQUEST", "POSE_XY",
          "POSE_HEADING")
OUTPUTS = ("STEERING_CMD", "LATCTL_STATUS", "LATCTL_ENGAGE_STATUS")
ROAD_WHEEL_ANGLE_MAX_RAD = 0.8  # the DBC range of STEERING_STATUS.ROAD_WHEEL_ANGLE


def default_dbc() -> Path:
    return repo_root() / "dbc" / "latctl.dbc"


@dataclass(frozen=True)
class Injection:
    """What to do wrong in one cycle (message names as in the DBC)."""

    drop: frozenset[str] = frozenset()
    bad_checksum: frozenset[str] = frozenset()
    freeze_counter: frozenset[str] = frozenset()
    override: dict[str, float] = field(default_factory=dict)  # signal name → value sent

    @property
    def any(self) -> bool:
        return bool(self.drop or self.bad_checksum or self.freeze_counter or self.override)


NO_INJECTION = Injection()


@dataclass(frozen=True)
class Reply:
    """One decoded output frame of latctld, with what the harness found wrong with it."""

    name: str
    signals: dict[str, float]
    rx_time_s: float       # time.monotonic() at reception (python-can's kernel timestamp base differs)
    crc_ok: bool
    counter_ok: bool


class FrameCodec:
    """cantools packing plus COUNTER/CHECKSUM, independent of any bus (tests use it alone)."""

    def __init__(self, dbc: str | Path | None = None) -> None:
        self.db = cantools.database.load_file(str(dbc or default_dbc()))
        self.by_name = {m.name: m for m in self.db.messages}
        self.by_id = {m.frame_id: m for m in self.db.messages}

    @staticmethod
    def _checksum_byte(msg: cantools.database.Message) -> int:
        sig = msg.get_signal_by_name("CHECKSUM")
        return sig.start // 8  # a whole little-endian byte

    def crc(self, msg: cantools.database.Message, data: bytes) -> int:
        return frame_checksum(msg.frame_id, data, self._checksum_byte(msg))

    def pack(self, name: str, signals: dict[str, float], counter: int,
             corrupt_checksum: bool = False) -> can.Message:
        msg = self.by_name[name]
        values = dict(signals, COUNTER=counter, CHECKSUM=0)
        data = bytearray(msg.encode(values, scaling=True, strict=False))
        crc = self.crc(msg, bytes(data))
        data[self._checksum_byte(msg)] = crc ^ 0x5A if corrupt_checksum else crc
        return can.Message(arbitration_id=msg.frame_id, data=bytes(data), is_extended_id=False)

    def unpack(self, frame: can.Message) -> tuple[str, dict[str, float], bool] | None:
        """(name, signals, crc_ok), or None for a frame this DBC does not know: another ID, an
        extended, remote or error frame with a matching number, or one of the wrong length
        (a socket's kernel filter applies only from its bind on, so strays do arrive)."""
        msg = self.by_id.get(frame.arbitration_id)
        if (msg is None or frame.is_extended_id or frame.is_remote_frame or frame.is_error_frame
                or len(frame.data) != msg.length):
            return None
        data = bytes(frame.data)
        sig = msg.decode(data, decode_choices=False, scaling=True)
        return msg.name, sig, self.crc(msg, data) == data[self._checksum_byte(msg)]


def output_ids(codec: FrameCodec) -> list[int]:
    """The frame IDs of latctld's outputs, the ones the vehicle's socket receives."""
    return [codec.by_name[n].frame_id for n in OUTPUTS]


class VehicleBus:
    """The vehicle's end of the bus: sends samples, collects latctld's replies."""

    def __init__(self, channel: str = "vcan0", dbc: str | Path | None = None,
                 bus: can.BusABC | None = None, codec: FrameCodec | None = None) -> None:
        """SocketCAN on `channel`, or the given `bus` (latctl.emulator.c_cycle.SimBus, or the
        socket a latctl.harness.LatctldOnVcan owns and shuts down); `codec`: one already
        loaded (else the DBC is read)."""
        self.codec = codec or FrameCodec(dbc)
        ids = output_ids(self.codec)
        if bus is None:
            bus = open_bus(channel, ids)
        else:
            bus.set_filters(rx_filters(ids))
        self.bus = bus
        self._tx_counter = {n: 0 for n in INPUTS}
        self._rx_counter: dict[str, int] = {}
        self._pose_counter = 0

    def close(self) -> None:
        self.bus.shutdown()

    def __enter__(self) -> "VehicleBus":
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()

    def send_sample(self, m: Measurement, inj: Injection = NO_INJECTION) -> None:
        """One cycle's six input frames, in the DBC's order."""
        angle = min(max(m.road_wheel_angle_rad, -ROAD_WHEEL_ANGLE_MAX_RAD), ROAD_WHEEL_ANGLE_MAX_RAD)
        values = {"VEHICLE_SPEED": {"VX": m.vx_m_s, "VY": m.vy_m_s},
                  "YAW_RATE": {"YAW_RATE": m.yaw_rate_rad_s},
                  "STEERING_STATUS": {"ROAD_WHEEL_ANGLE": angle,
                                      "DRIVER_TORQUE": m.driver_torque_nm,
                                      "EPS_STATE": m.eps_state},
                  "ADAS_REQUEST": {"ENGAGE": int(m.engage)},
                  "POSE_XY": {"X": m.x_m, "Y": m.y_m},
                  "POSE_HEADING": {"HEADING": m.heading_rad}}
        for name in INPUTS:
            sig = {k: inj.override.get(k, v) for k, v in values[name].items()}
            pose = name.startswith("POSE_")
            counter = self._pose_counter if pose else self._tx_counter[name]
            if name in inj.drop:
                continue
            self.bus.send(self.codec.pack(name, sig, counter, name in inj.bad_checksum))
            if not pose and name not in inj.freeze_counter:
                self._tx_counter[name] = (counter + 1) % 16
        pose_sent = {"POSE_XY", "POSE_HEADING"} - inj.drop
        if pose_sent and not inj.freeze_counter & pose_sent:
            # +1 per frame sent: a pose sample whose halves were all dropped does not count
            self._pose_counter = (self._pose_counter + 1) % 16

    def receive(self, timeout_s: float) -> Reply | None:
        """The next output frame of latctld, or None after timeout_s."""
        deadline = time.monotonic() + timeout_s
        while True:
            left = deadline - time.monotonic()
            frame = self.bus.recv(timeout=max(0.0, left))
            if frame is None:
                return None
            got = self.codec.unpack(frame)
            if got is None:
                if left <= 0.0:
                    return None
                continue
            name, sig, crc_ok = got
            counter = int(sig["COUNTER"])
            prev = self._rx_counter.get(name)
            self._rx_counter[name] = counter
            return Reply(name, sig, time.monotonic(), crc_ok,
                         prev is None or counter == (prev + 1) % 16)
