"""latctld on a vcan interface with what a run around it needs, set up and torn down in one
place: the trajectory object, the socket the caller talks to latctld on, a candump log of the
bus, and the daemon."""

from __future__ import annotations

import contextlib
import signal
from collections.abc import Iterable
from pathlib import Path

import can

from .bus import CanDump, open_bus
from .daemon import LATCTLD, LatctldProcess, StopReport, latctld_args
from .trajectory import Trajectory

TEARDOWN_STOP_S = 10.0


class LatctldOnVcan:
    """`with LatctldOnVcan("vcan0", log=..., traj="/name", points=..., rx_ids=...) as s:`

    On entry, in this order: the trajectory object `traj` (s.traj; published with `points`,
    or `traj_file` put in place as is, else none until s.traj.publish), the socket s.bus
    receiving `rx_ids` (None: no socket), candump into `can_log` (frames `can_log_ids`), then
    latctld with its log in `log`, and (unless wait_start=False) the wait for its start line:
    a DaemonError, with the log's tail, if it exits or never gets there. On exit, in reverse:
    latctld stopped if it still runs (SIGTERM, SIGKILL after 10 s), candump, the socket, the
    trajectory object removed.
    `options` are latctld's (latctl.harness.daemon.latctld_args)."""

    def __init__(self, iface: str = "vcan0", *, log: Path, traj: str | None = None,
                 points=None, traj_file: Path | None = None, capacity: int | None = None,
                 rx_ids: Iterable[int] | None = None, can_log: Path | None = None,
                 can_log_ids: Iterable[int] = (),
                 wait_start: bool = True, latctld: Path = LATCTLD, cwd: Path | None = None,
                 **options) -> None:
        self.iface = iface
        self.args = latctld_args(iface, traj=traj, **options)
        self.trace_path: Path | None = options.get("trace")
        self._plan = dict(log=log, traj=traj, points=points, traj_file=traj_file,
                          capacity=capacity,
                          rx_ids=None if rx_ids is None else list(rx_ids), can_log=can_log,
                          can_log_ids=list(can_log_ids), wait_start=wait_start,
                          latctld=latctld, cwd=cwd)
        self.traj: Trajectory | None = None
        self.bus: can.BusABC | None = None
        self.can_dump: CanDump | None = None
        self.daemon: LatctldProcess | None = None
        self._stack = contextlib.ExitStack()

    def __enter__(self) -> "LatctldOnVcan":
        p = self._plan
        try:
            if p["traj"] is not None:
                self.traj = self._stack.enter_context(Trajectory(p["traj"], p["capacity"]))
                if p["points"] is not None:
                    self.traj.publish(p["points"])
                if p["traj_file"] is not None:
                    self.traj.install(p["traj_file"])
            if p["rx_ids"] is not None:
                self.bus = open_bus(self.iface, p["rx_ids"])
                self._stack.callback(self.bus.shutdown)
            if p["can_log"] is not None:
                self.can_dump = CanDump(self.iface, p["can_log_ids"], p["can_log"])
                self._stack.callback(self.can_dump.stop)
            self.daemon = LatctldProcess(self.args, p["log"], p["latctld"], p["cwd"])
            self._stack.callback(self.daemon.stop, signal.SIGTERM, TEARDOWN_STOP_S)
            if p["wait_start"]:
                self.daemon.wait_started()
        except BaseException:
            self._stack.close()
            raise
        return self

    def __exit__(self, *exc: object) -> None:
        self._stack.close()

    def stop(self, sig: int = signal.SIGTERM, timeout_s: float = 30.0) -> StopReport:
        assert self.daemon is not None, "stop() outside the with block"
        return self.daemon.stop(sig, timeout_s)

    def trace_rows(self) -> list[dict[str, float]]:
        """latctld's --trace rows (complete after stop(): it flushes about once a second)."""
        assert self.trace_path is not None, "latctld was started without --trace"
        lines = Path(self.trace_path).read_text().splitlines()
        head = lines[0].split(",")
        return [dict(zip(head, map(float, ln.split(",")))) for ln in lines[1:]
                if ln.count(",") == len(head) - 1]
