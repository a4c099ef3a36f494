"""The harness's CAN sockets: python-can on SocketCAN with the kernel filter given at creation,
and candump recording the bus into a log file."""

from __future__ import annotations

import subprocess
import time
from collections.abc import Iterable
from pathlib import Path

import can

# A send-only socket still gets a filter: one that no frame of the project matches (an extended
# ID whose low 11 bits are 0x7FF), so its receive queue never fills.
_RECEIVE_NOTHING = [{"can_id": 0x7FF, "can_mask": 0x7FF, "extended": True}]


def rx_filters(ids: Iterable[int]) -> list[dict]:
    """python-can filters passing exactly the standard frames `ids`."""
    return [{"can_id": i, "can_mask": 0x7FF, "extended": False} for i in ids]


def open_bus(iface: str, rx_ids: Iterable[int] | None) -> can.BusABC:
    """A SocketCAN socket on `iface` receiving the standard frames `rx_ids` only, or none with
    rx_ids None (a sender). The kernel applies the filter from its bind on: a frame sent just
    before may still arrive (latctl.emulator.canio.FrameCodec.unpack drops strays)."""
    filters = _RECEIVE_NOTHING if rx_ids is None else rx_filters(rx_ids)
    if not Path("/sys/class/net", iface).exists():
        raise OSError(f"CAN interface '{iface}' does not exist (run inside build/bin/vcan-run, "
                      "which brings vcan0 and vcan1 up)")
    return can.Bus(interface="socketcan", channel=iface, can_filters=filters)


def drain(bus: can.BusABC) -> None:
    """Drop what is queued on the socket."""
    while bus.recv(0.0) is not None:
        pass


class CanDump:
    """candump -L of the standard frames `ids` on `iface` into `out` (candump's log format:
    canplayer, cantools and latctl-replay read it). Started before latctld, it sees its first
    frame; stop() waits as long again, so the last frames reach the file."""

    SETTLE_S = 0.2  # candump binds its socket; at the end, it drains

    def __init__(self, iface: str, ids: Iterable[int], out: Path) -> None:
        self.out = out
        self._file = out.open("w")
        spec = ",".join(f"{i:03X}:7FF" for i in sorted(ids))
        self.proc = subprocess.Popen(["candump", "-L", f"{iface},{spec}"], stdout=self._file,
                                     stderr=subprocess.DEVNULL)
        time.sleep(self.SETTLE_S)

    def stop(self) -> None:
        if self.proc.poll() is None:
            time.sleep(self.SETTLE_S)
            self.proc.terminate()
        self.proc.wait()
        self._file.close()
