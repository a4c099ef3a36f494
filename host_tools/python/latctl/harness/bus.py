"""The harness's CAN sockets: python-can on SocketCAN with the kernel filter given at creation,
and candump recording the bus into a log file."""

from __future__ import annotations

import os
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
    frame. Its output is line-buffered (stdbuf), so the file grows with every frame it has read;
    stop() waits until the file has not grown for SETTLE_S: on a loaded machine candump can be
    behind by more than any fixed wait, and SIGTERM drops what is still queued on its socket
    (a log short of latctld's last replies made the MCU replay's frame counts differ)."""

    SETTLE_S = 0.2   # candump binds its socket; at the end, the file must be still this long
    DRAIN_MAX_S = 10.0

    def __init__(self, iface: str, ids: Iterable[int], out: Path) -> None:
        self.out = out
        self._file = out.open("w")
        spec = ",".join(f"{i:03X}:7FF" for i in sorted(ids))
        self.proc = subprocess.Popen(["stdbuf", "-oL", "candump", "-L", f"{iface},{spec}"],
                                     stdout=self._file, stderr=subprocess.DEVNULL)
        self._wait_for_socket()
        time.sleep(self.SETTLE_S)

    def _wait_for_socket(self) -> None:
        """Until candump holds its CAN socket (binding follows at once): a fixed sleep alone
        let a loaded machine start the run before candump listened."""
        fds = Path(f"/proc/{self.proc.pid}/fd")
        deadline = time.monotonic() + self.DRAIN_MAX_S
        while time.monotonic() < deadline and self.proc.poll() is None:
            try:
                if any(os.readlink(f).startswith("socket:") for f in fds.iterdir()):
                    return
            except OSError:  # an fd closed while listed, or the process gone
                pass
            time.sleep(0.01)

    def stop(self) -> None:
        if self.proc.poll() is None:
            deadline = time.monotonic() + self.DRAIN_MAX_S
            size = -1
            while time.monotonic() < deadline:
                now = self.out.stat().st_size
                if now == size:
                    break
                size = now
                time.sleep(self.SETTLE_S)
            self.proc.terminate()
        self.proc.wait()
        self._file.close()
