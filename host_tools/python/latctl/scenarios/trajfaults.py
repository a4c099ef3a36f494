"""A trajectory writer that dies in the middle of a write (for the fault scenarios).

Run as `python -m latctl.scenarios.trajfaults NAME`: it maps the shm object, makes the seqlock
sequence odd (write in progress), scribbles NaN over the first half of the points, prints
"torn" and waits to be SIGKILLed — exactly the state a planner crashing mid-publish leaves.
Only the documented layout (platform/linux/shm/traj_shm.h) is used, not the writer class, so the
scribbling cannot be "fixed" by the writer's own code.
"""
from __future__ import annotations

import mmap
import os
import struct
import subprocess
import sys
import time

from ..traj_shm import HEADER_BYTES, POINT_BYTES, shm_path

_SEQ_OFFSET = 16
_COUNT_OFFSET = 24


def _tear(name: str) -> None:
    fd = os.open(shm_path(name), os.O_RDWR)
    mm = mmap.mmap(fd, os.fstat(fd).st_size)
    os.close(fd)
    seq = struct.unpack_from("<Q", mm, _SEQ_OFFSET)[0]
    struct.pack_into("<Q", mm, _SEQ_OFFSET, seq + 1 if seq % 2 == 0 else seq + 2)
    count = struct.unpack_from("<I", mm, _COUNT_OFFSET)[0]
    nan = struct.pack("<f", float("nan")) * 4
    for i in range(count // 2):
        mm[HEADER_BYTES + i * POINT_BYTES:HEADER_BYTES + (i + 1) * POINT_BYTES] = nan
    print("torn", flush=True)
    while True:
        time.sleep(60)


def kill_writer_mid_write(name: str, timeout_s: float = 30.0) -> None:
    """Start the tearing writer, wait until it is inside its write, SIGKILL it."""
    proc = subprocess.Popen([sys.executable, "-m", __name__, name], stdout=subprocess.PIPE,
                            text=True)
    try:
        assert proc.stdout is not None
        line = proc.stdout.readline()
        if line.strip() != "torn":
            raise RuntimeError(f"tearing writer did not start (said {line!r})")
    finally:
        proc.kill()
        proc.wait(timeout=timeout_s)


if __name__ == "__main__":
    _tear(sys.argv[1])
