"""Fixtures of the robustness tests (they run inside build/bin/vcan-run: vcan0 must exist)."""

from __future__ import annotations

import itertools
import os
from pathlib import Path

import pytest

import rig

_names = itertools.count()


def pytest_configure(config):
    assert Path("/sys/class/net", rig.IFACE).exists(), \
        f"no {rig.IFACE}: run these tests through build/bin/vcan-run"
    assert rig.LATCTLD.exists(), f"{rig.LATCTLD} missing: run `make` first"


@pytest.fixture(scope="session")
def bus():
    b = rig.open_bus(receive_outputs=True)
    yield b
    b.shutdown()


def drain(bus) -> None:
    while bus.recv(0.0) is not None:
        pass


@pytest.fixture
def traj():
    t = rig.Trajectory(f"/latctl_rob_{os.getpid()}_{next(_names)}")
    yield t
    t.close()


class Session:
    """A lock-step latctld with a published straight trajectory; checked when it stops."""

    def __init__(self, tmp_path: Path, bus, traj: rig.Trajectory):
        self.tmp_path, self.bus, self.traj = tmp_path, bus, traj
        self.daemon: rig.Daemon | None = None
        self.drive = rig.LockStep(bus)

    def start(self, publish: bool = True, **kw) -> "Session":
        if publish:
            self.traj.publish()
        drain(self.bus)
        self.daemon = rig.Daemon(self.tmp_path, self.traj.name, **kw)
        return self

    def finish(self) -> rig.StopReport:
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


@pytest.fixture
def session(tmp_path, bus, traj):
    s = Session(tmp_path, bus, traj)
    yield s
    if s.daemon is not None and s.daemon.report is None:
        s.finish()
