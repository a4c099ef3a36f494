"""Fixtures of the robustness tests (they run inside build/bin/vcan-run: vcan0 must exist)."""

from __future__ import annotations

import itertools
import os
from pathlib import Path

import pytest

import rig
from latctl.harness import LatctldOnVcan, StopReport
from latctl.harness.daemon import LATCTLD

_names = itertools.count()


def pytest_configure(config):
    assert Path("/sys/class/net", rig.IFACE).exists(), \
        f"no {rig.IFACE}: run these tests through build/bin/vcan-run"
    assert LATCTLD.exists(), f"{LATCTLD} missing: run `make` first"


@pytest.fixture
def traj_name() -> str:
    """A trajectory object name of its own for each test."""
    return f"/latctl_rob_{os.getpid()}_{next(_names)}"


class Session:
    """A lock-step latctld with a published straight trajectory; checked when it stops."""

    def __init__(self, tmp_path: Path, traj_name: str):
        self.tmp_path, self.traj_name = tmp_path, traj_name
        self.on_vcan: LatctldOnVcan | None = None
        self.daemon = None
        self.drive: rig.LockStep | None = None

    def start(self, publish: bool = True, **kw) -> "Session":
        self.on_vcan = rig.latctld(self.tmp_path, self.traj_name,
                                   points=rig.straight_points() if publish else None, **kw)
        self.on_vcan.__enter__()
        self.bus, self.traj, self.daemon = self.on_vcan.bus, self.on_vcan.traj, self.on_vcan.daemon
        self.drive = rig.LockStep(self.bus)
        return self

    def finish(self) -> StopReport:
        """SIGTERM; latctld must exit 0 after a last STEERING_CMD with ACTIVE=0."""
        rep = self.daemon.stop()
        last = None
        while (m := self.bus.recv(0.5)) is not None:
            if m.arbitration_id == rig.STEERING.frame_id:
                last = self.drive.check.frame(m.arbitration_id, bytes(m.data))
        assert rep.returncode == 0, rep.log
        assert last is not None and int(last["ACTIVE"]) == 0, f"final STEERING_CMD {last}"
        self.drive.check.assert_clean()
        return rep

    def trace(self) -> list[dict[str, float]]:
        return self.on_vcan.trace_rows()

    def close(self) -> None:
        if self.on_vcan is not None:
            self.on_vcan.__exit__(None, None, None)


@pytest.fixture
def session(tmp_path, traj_name):
    s = Session(tmp_path, traj_name)
    yield s
    try:
        if s.daemon is not None and s.daemon.report is None:
            s.finish()
    finally:
        s.close()
