"""POSIX shm names and their /dev/shm files, without numpy: the vcan harness puts a trajectory
object written on the host into the VM's /dev/shm, and importing numpy there costs about a
minute under emulation (latctl.traj_shm, the writer and reader, re-exports these)."""

from __future__ import annotations

import os


class TrajShmError(RuntimeError):
    """The object is missing, too small, or not a v1 trajectory object."""


def shm_path(name: str) -> str:
    """/dev/shm path of a POSIX shm name ("/latctl_traj" or "latctl_traj")."""
    base = name.lstrip("/")
    if not base or "/" in base:
        raise TrajShmError(f"bad shm name {name!r}: one path component, e.g. /latctl_traj")
    return os.path.join("/dev/shm", base)


def unlink(name: str) -> None:
    """Remove the object (shm_unlink); missing is not an error."""
    try:
        os.unlink(shm_path(name))
    except FileNotFoundError:
        pass
