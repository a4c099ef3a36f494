"""One harness for latctld on a vcan interface, used by the HIL scenarios (latctl.scenarios.
runner), the robustness tests (tests/robustness), the vcan session of tests/python and the
end-to-end benchmark (bench/e2e_vcan.py).

session.py     LatctldOnVcan: trajectory, socket, candump, daemon; torn down in reverse
daemon.py      latctld as a child process: command line, log file, start line, stop
bus.py         SocketCAN sockets with their kernel filter, candump
trajectory.py  the trajectory shm object latctld reads

Standard library and python-can only at import (numpy when a trajectory is written): inside the
TCG VM of build/bin/vcan-run importing numpy or cantools costs about a minute.
"""

from .bus import CanDump, drain, open_bus
from .daemon import DaemonError, LatctldProcess, StopReport
from .session import LatctldOnVcan
from .trajectory import Trajectory

__all__ = ["CanDump", "DaemonError", "LatctldOnVcan", "LatctldProcess", "StopReport",
           "Trajectory", "drain", "open_bus"]
