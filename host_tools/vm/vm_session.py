"""One command run inside the vcan VM: job directory, qemu, and the live relay of its streams.

The guest sees the host's root over 9p, so the job directory (a fresh temporary directory on
the host) is visible to it at the same path; the kernel command line names it. The command's
stdin, stdout and stderr travel over virtio-serial ports, one Unix socket each on the host
side, so they stay separate and live; a fourth port, "ctl", carries "ready" and "status N"
from the guest and signal names (INT, TERM, HUP, PIPE) to it. Stdlib only.
"""

import ctypes
import os
import re
import resource
import selectors
import shlex
import shutil
import signal
import socket
import subprocess
import sys
import tempfile
import threading
import time
from pathlib import Path

import kernel_cache

HERE = Path(__file__).resolve().parent
GUEST_SCRIPT = HERE / "guest-run.sh"
PORTS = ("stdin", "stdout", "stderr", "ctl")
PR_SET_PDEATHSIG = 1
EXIT_TIMEOUT = 124      # like timeout(1)
EXIT_VM_FAILED = 125    # the VM could not run the command or ended without its status
# Two vCPUs let a daemon and an emulator run at once; VCAN_RUN_SMP=1 boots faster (~3 s CPU).
SMP = os.environ.get("VCAN_RUN_SMP", "2")
SAFE_PATH = re.compile(r"^[A-Za-z0-9/._-]+$")
SHELL_NAME = re.compile(r"^[A-Za-z_][A-Za-z0-9_]*$")
# Host limits the command keeps in the VM (the guest kernel's defaults differ), as busybox
# ash's ulimit flag and unit in bytes.
LIMITS = (("n", resource.RLIMIT_NOFILE, 1), ("l", resource.RLIMIT_MEMLOCK, 1024),
          ("s", resource.RLIMIT_STACK, 1024), ("c", resource.RLIMIT_CORE, 512),
          ("r", resource.RLIMIT_RTPRIO, 1), ("u", resource.RLIMIT_NPROC, 1))


def _ulimits() -> list:
    lines = []
    for flag, res, unit in LIMITS:
        soft, hard = (("unlimited" if v == resource.RLIM_INFINITY else str(v // unit))
                      for v in resource.getrlimit(res))
        # Both to the hard limit first (never EINVAL for root), then the soft one down.
        lines += [f"ulimit -{flag} {hard}", f"ulimit -S -{flag} {soft}"]
    return lines


def _job_dir() -> Path:
    """A fresh host directory whose path fits the kernel command line and a socket address."""
    base = tempfile.gettempdir()
    if not SAFE_PATH.match(base) or len(base) > 60:
        base = "/tmp"
    return Path(tempfile.mkdtemp(prefix="vcan-run-", dir=base))


def _resolve(cmd0: str):
    """The file the caller's execvp would run for cmd0 (busybox ash would prefer its applets)."""
    if "/" in cmd0:
        return cmd0
    return shutil.which(cmd0, path=os.environ.get("PATH", os.defpath))


def _write_job(job: Path, cmd, path: str, ifaces) -> None:
    """job.sh, run by busybox ash under `env -i`: limits, cwd, the caller's env, then exec."""
    shutil.copy2(GUEST_SCRIPT, job / "guest-run.sh")
    (job / "vm.conf").write_text(f"ifaces={shlex.quote(' '.join(ifaces))}\n"
                                 f"hostname={shlex.quote(socket.gethostname())}\n")
    q = shlex.quote
    lines = ["echo $$ >" + q(str(job / "pid"))] + _ulimits()
    lines.append(f"cd -- {q(os.getcwd())} || exit {EXIT_VM_FAILED}")
    # What ash itself exported goes; variables whose names a shell cannot export (bash's
    # exported functions) are left out.
    lines.append("unset PATH PWD OLDPWD SHLVL")
    lines += [f"export {k}={q(v)}" for k, v in os.environ.items() if SHELL_NAME.match(k)]
    lines.append(f"exec -a {q(cmd[0])} {q(path)} " + " ".join(q(a) for a in cmd[1:]))
    (job / "job.sh").write_text("\n".join(lines) + "\n")


def _qemu_argv(job: Path, kernel: Path, initrd: Path, mtdram, debug: bool) -> list:
    # tsc=reliable: TCG's TSC is steady (checked: guest and host clocks agree to 0.3 %), and
    # the boot-time TSC checks of a second vCPU cost seconds under TCG.
    append = ["console=ttyS0", "panic=-1", "random.trust_cpu=on", "mitigations=off",
              "tsc=reliable", f"vcanrun.job={job}"]
    append += ["loglevel=7"] if debug else ["quiet", "loglevel=0"]
    if mtdram:
        append.append(f"vcanrun.mtdram={mtdram[0]}:{mtdram[1]}")
    argv = ["qemu-system-x86_64", "-accel", "tcg", "-cpu", "max", "-m", "2048", "-smp", SMP,
            "-nodefaults", "-no-user-config", "-display", "none", "-no-reboot", "-net", "none",
            "-monitor", "none", "-serial", f"file:{job}/console.log",
            "-kernel", str(kernel), "-initrd", str(initrd), "-append", " ".join(append),
            "-fsdev", "local,id=hostroot,path=/,security_model=passthrough,multidevs=remap",
            "-device", "virtio-9p-pci,fsdev=hostroot,mount_tag=hostroot",
            "-device", "virtio-serial-pci,id=vser"]
    for nr, name in enumerate(PORTS, start=1):
        argv += ["-chardev", f"socket,id=c{nr},path={job}/{name}.sock",
                 "-device", f"virtserialport,bus=vser.0,nr={nr},chardev=c{nr},name={name}"]
    return argv


def _die_with_parent() -> None:
    """In the qemu child before exec: SIGKILL it if vcan-run dies (even by SIGKILL), so a
    killed vcan-run never leaves a VM running. qemu has its own session, so a terminal's
    Ctrl-C reaches vcan-run only, which forwards it to the command."""
    libc = ctypes.CDLL(None, use_errno=True)
    libc.prctl(PR_SET_PDEATHSIG, signal.SIGKILL, 0, 0, 0)


def _write_all(fd: int, data: bytes) -> None:
    view = memoryview(data)
    while view:
        view = view[os.write(fd, view):]


class _Session:
    def __init__(self, job: Path, timeout):
        self.job = job
        self.deadline = time.monotonic() + timeout if timeout else None
        self.timeout = timeout
        self.listeners = {}
        self.conns = {}
        self.qemu = None
        self.status = None
        self.ready = False
        self.forwarded = set()
        self.ctl_buf = b""
        self.out_broken = set()
        self.marks = {}

    def listen(self):
        for name in PORTS:
            s = socket.socket(socket.AF_UNIX, socket.SOCK_STREAM)
            s.bind(str(self.job / f"{name}.sock"))
            s.listen(1)
            self.listeners[name] = s

    def start(self, argv):
        log = open(self.job / "qemu.log", "wb")
        self.marks["qemu"] = time.monotonic()
        self.qemu = subprocess.Popen(argv, stdin=subprocess.DEVNULL, stdout=log, stderr=log,
                                     start_new_session=True, preexec_fn=_die_with_parent)
        log.close()
        for name, s in self.listeners.items():
            s.settimeout(30)
            try:
                self.conns[name] = s.accept()[0]
            except socket.timeout:
                return False
            s.close()
        return True

    def diagnostics(self) -> str:
        parts = []
        for name in ("qemu.log", "console.log"):
            path = self.job / name
            if path.exists() and path.stat().st_size:
                text = path.read_bytes().decode(errors="replace").strip().splitlines()[-30:]
                parts.append(f"--- {name} (last lines) ---\n" + "\n".join(text))
        return "\n".join(parts)

    def timings(self) -> str:
        m = self.marks
        steps = [("boot (qemu start to ready)", "qemu", "ready"),
                 ("command (ready to status)", "ready", "status"),
                 ("power-off (status to qemu exit)", "status", "end")]
        return "vcan-run: timings: " + ", ".join(
            f"{label} {m[b] - m[a]:.2f} s" for label, a, b in steps if a in m and b in m)

    def kill(self):
        if self.qemu and self.qemu.poll() is None:
            self.qemu.kill()
            self.qemu.wait()

    def send_signal(self, name: str) -> bool:
        """Forward a signal name to the guest; False if the guest cannot take it yet."""
        if not self.ready or name in self.forwarded:
            return False
        self.forwarded.add(name)
        try:
            self.conns["ctl"].sendall(name.encode() + b"\n")
        except OSError:
            return False
        return True

    def _stdin_relay(self):
        sock = self.conns["stdin"]
        try:
            while True:
                data = os.read(0, 65536)
                if not data:
                    break
                sock.sendall(data)
        except OSError:
            pass
        try:
            sock.shutdown(socket.SHUT_RDWR)
        except OSError:
            pass

    def _on_ctl(self, data: bytes):
        self.ctl_buf += data
        while b"\n" in self.ctl_buf:
            line, self.ctl_buf = self.ctl_buf.split(b"\n", 1)
            words = line.decode(errors="replace").split()
            if words == ["ready"] and not self.ready:
                self.ready = True
                self.marks["ready"] = time.monotonic()
                threading.Thread(target=self._stdin_relay, daemon=True).start()
            elif len(words) == 2 and words[0] == "status" and words[1].isdigit():
                self.status = int(words[1])
                self.marks["status"] = time.monotonic()

    def relay(self) -> int:
        """Pass the streams through until the VM ends; return the command's exit status."""
        sel = selectors.DefaultSelector()
        targets = {"stdout": 1, "stderr": 2}
        for name in ("stdout", "stderr", "ctl"):
            sel.register(self.conns[name], selectors.EVENT_READ, name)
        open_streams = 3
        while open_streams:
            wait = None if self.deadline is None else max(0.0, self.deadline - time.monotonic())
            events = sel.select(wait)
            if not events and self.deadline is not None and time.monotonic() >= self.deadline:
                self.kill()
                print(f"vcan-run: timeout: the command did not finish within {self.timeout:g} s; "
                      "VM killed", file=sys.stderr, flush=True)
                return EXIT_TIMEOUT
            for key, _ in events:
                name = key.data
                try:
                    data = key.fileobj.recv(65536)
                except OSError:
                    data = b""
                if not data:
                    sel.unregister(key.fileobj)
                    open_streams -= 1
                elif name == "ctl":
                    self._on_ctl(data)
                elif name not in self.out_broken:
                    try:
                        _write_all(targets[name], data)
                    except BrokenPipeError:
                        # As natively: the command learns of the closed pipe through SIGPIPE.
                        self.out_broken.add(name)
                        self.send_signal("PIPE")
        self.qemu.wait()
        self.marks["end"] = time.monotonic()
        if self.status is None:
            print("vcan-run: the VM ended without the command's exit status\n"
                  + self.diagnostics(), file=sys.stderr, flush=True)
            return EXIT_VM_FAILED
        return self.status


def run(cmd, ifaces, mtdram=None, timeout=None, debug=False) -> int:
    """Run `cmd` in the VM with `ifaces` (vcan) up; return its exit status (124 on timeout)."""
    path = _resolve(cmd[0])
    if path is None:  # no boot needed to say so
        print(f"vcan-run: {cmd[0]}: command not found", file=sys.stderr)
        return 127
    try:
        kernel, initrd = kernel_cache.prepare()
    except kernel_cache.CacheError as exc:
        print(f"vcan-run: cannot prepare the VM: {exc}", file=sys.stderr)
        return EXIT_VM_FAILED
    job = _job_dir()
    session = _Session(job, timeout)
    caught = {}

    def on_signal(signum, _frame):
        name = signal.Signals(signum).name[3:]
        if not session.send_signal(name):
            caught["signum"] = signum
            session.kill()

    try:
        _write_job(job, cmd, path, ifaces)
        session.listen()
        for s in (signal.SIGINT, signal.SIGTERM, signal.SIGHUP):
            signal.signal(s, on_signal)
        if not session.start(_qemu_argv(job, kernel, initrd, mtdram, debug)):
            session.kill()
            print("vcan-run: qemu did not connect its serial ports\n" + session.diagnostics(),
                  file=sys.stderr)
            return EXIT_VM_FAILED
        rc = session.relay()
        if "signum" in caught:
            return 128 + caught["signum"]
        if debug:
            print(session.diagnostics() + "\n" + session.timings(), file=sys.stderr)
        return rc
    finally:
        session.kill()
        if os.environ.get("VCAN_RUN_KEEP"):
            print(f"vcan-run: job directory kept: {job}", file=sys.stderr)
        else:
            shutil.rmtree(job, ignore_errors=True)
