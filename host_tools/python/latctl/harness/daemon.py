"""latctld as a child process: its command line, its log in a file (a pipe could fill and block
it), the wait for its start line, and a stop that always ends it."""

from __future__ import annotations

import re
import signal
import subprocess
import time
from dataclasses import dataclass
from pathlib import Path

from ..tree import built_binary

LATCTLD = built_binary("latctld")
START_TIMEOUT_S = 30.0
# printed once its CAN socket is bound and its loop is set up (latctld's main.c, run()): a frame
# sent before could be heard in part, so a lock-step run would not be reproducible
START_LINE = re.compile(r"^latctld \S+: .* (timer|frame) trigger$", re.M)
LOG_TAIL_LINES = 20


class DaemonError(RuntimeError):
    """latctld did not start, died, or did not answer (the message ends with its log's tail)."""


def latctld_args(iface: str, *, vehicle: Path | None = None, table: Path | None = None,
                 traj: str | None = None, trigger: str | None = None, rate_hz: float | None = None,
                 trace: Path | None = None, lcm: str | None = None,
                 engage_hold_ms: int | None = None, traj_stale_ms: int | None = None,
                 extra: tuple = ()) -> list[str]:
    """latctld's options; None leaves latctld's default (platform/linux/daemon/cli.c's usage)."""
    opts = {"--can": iface, "--vehicle": vehicle, "--table": table, "--traj": traj,
            "--trigger": trigger, "--rate": None if rate_hz is None else f"{rate_hz:g}",
            "--trace": trace, "--lcm": lcm, "--engage-hold-ms": engage_hold_ms,
            "--traj-stale-ms": traj_stale_ms}
    args = [s for k, v in opts.items() if v is not None for s in (k, str(v))]
    return args + [str(a) for a in extra]


@dataclass
class StopReport:
    returncode: int | None
    log: str

    def line(self, start: str) -> str:
        return next((ln for ln in self.log.splitlines() if ln.startswith(start)), "")


class LatctldProcess:
    """Starts `binary args` at once, stdout and stderr into `log_path`."""

    def __init__(self, args: list[str], log_path: Path, binary: Path = LATCTLD,
                 cwd: Path | None = None) -> None:
        if not binary.exists():
            raise DaemonError(f"{binary} is missing: run make")
        self.cmd = [str(binary), *args]
        self.log_path = log_path
        self._log = log_path.open("w")
        self.started_at = time.monotonic()  # timer mode: its cycles are counted from here
        self.proc = subprocess.Popen(self.cmd, stdout=self._log, stderr=subprocess.STDOUT,
                                     cwd=cwd)
        self.report: StopReport | None = None

    @property
    def pid(self) -> int:
        return self.proc.pid

    @property
    def returncode(self) -> int | None:
        return self.proc.poll()

    def running(self) -> bool:
        return self.proc.poll() is None

    def log(self) -> str:
        return self.log_path.read_text(errors="replace")

    def failure(self, what: str) -> DaemonError:
        tail = "\n".join(self.log().splitlines()[-LOG_TAIL_LINES:])
        return DaemonError(f"{what} ({' '.join(self.cmd)}; log {self.log_path}):\n{tail}")

    def check_running(self, when: str) -> None:
        """DaemonError if latctld has exited (`when`: "at start", "during the run", ...)."""
        if not self.running():
            raise self.failure(f"latctld exited with {self.proc.returncode} {when}")

    def wait_for(self, pattern: re.Pattern | str, timeout_s: float, what: str) -> None:
        """Until the log matches `pattern` (a regex, or text it contains)."""
        deadline = time.monotonic() + timeout_s
        while True:
            text = self.log()
            if pattern.search(text) if isinstance(pattern, re.Pattern) else pattern in text:
                return
            self.check_running(f"before {what}")
            if time.monotonic() >= deadline:
                raise self.failure(f"latctld: no {what} within {timeout_s:g} s")
            time.sleep(0.02)

    def wait_started(self, timeout_s: float = START_TIMEOUT_S) -> None:
        self.wait_for(START_LINE, timeout_s, "start line")

    def send_signal(self, sig: int) -> None:
        self.proc.send_signal(sig)

    def wait(self, timeout_s: float) -> int:
        return self.proc.wait(timeout_s)

    def stop(self, sig: int = signal.SIGTERM, timeout_s: float = 30.0) -> StopReport:
        """`sig`, then SIGKILL if it has not exited within timeout_s; the exit status and the
        whole log. Once stopped, the same report again."""
        if self.report is None:
            if self.proc.poll() is None:
                self.proc.send_signal(sig)
            try:
                self.proc.wait(timeout_s)
            except subprocess.TimeoutExpired:
                self.proc.kill()
                self.proc.wait()
            self._log.close()
            self.report = StopReport(self.proc.returncode, self.log())
        return self.report
