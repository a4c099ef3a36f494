"""The planner's side of latctld --traj: one named shm object, written with latctl.traj_shm (the
project's writer), removed at close."""

from __future__ import annotations

import shutil
from pathlib import Path

from .. import shm_name


class Trajectory:
    """An object named `name` (a stale one of that name is removed first). Nothing is published
    until publish(): latctld started before sees no trajectory (NO_TRAJ)."""

    def __init__(self, name: str, capacity: int | None = None) -> None:
        self.name = name
        self.capacity = capacity  # points; None: traj_shm's default
        shm_name.unlink(name)
        self.writer = None

    def _writer(self):
        if self.writer is None:
            # imported here: numpy, which costs a minute inside the VM, is needed only to write
            from ..traj_shm import TrajShmWriter
            self.writer = TrajShmWriter(self.name, self.capacity)
        return self.writer

    def publish(self, map_points) -> None:
        """(N, 4) map-frame x, y, θ, κ (float64), by the project's local-origin rule."""
        self._writer().publish(map_points)

    def publish_raw(self, points, origin_mm: tuple[int, int] = (0, 0)) -> None:
        """Local float32 (N, 4) points with no content check: to offer latctld garbage."""
        self._writer().publish_local(origin_mm[0], origin_mm[1], points)

    def touch(self) -> None:
        """A new publish time, same content (the heartbeat that keeps it from going stale)."""
        assert self.writer is not None, "touch() before publish()"
        self.writer.touch()

    def install(self, object_file: Path) -> None:
        """Put an object written elsewhere (another machine's /dev/shm, saved to a file) in
        place as is."""
        shutil.copyfile(object_file, shm_name.shm_path(self.name))

    def close(self) -> None:
        if self.writer is not None:
            self.writer.close()
            self.writer = None
        shm_name.unlink(self.name)

    def __enter__(self) -> "Trajectory":
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()
