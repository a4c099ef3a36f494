"""Run by test_vcan_run.py inside `vcan-run --ifaces vcan0,vcan1 --mtdram 1024:64`.

Looks at the system it was given and prints one JSON object of raw observations to stdout;
the test judges them. Writes a marker line to stderr and exits 42, so the caller can check the
stream separation and the exit status. Uses only the tools a user would (can-utils, python-can,
mtd-utils, POSIX shm through mmap), each checked against what this script itself sent.
"""
import json
import mmap
import os
import re
import socket
import struct
import subprocess
import sys
import time

import can

EXIT_CODE = 42
STDERR_MARKER = "vcan-probe: this line goes to stderr only"


def can_utils_round_trip(iface: str, frame: str) -> str:
    """candump's log line for `frame`, resent until candump (just started) has bound."""
    dump = subprocess.Popen(["candump", "-L", "-n", "1", iface], stdout=subprocess.PIPE,
                            text=True)
    deadline = time.monotonic() + 10
    while dump.poll() is None and time.monotonic() < deadline:
        subprocess.run(["cansend", iface, frame], check=True)
        time.sleep(0.2)
    if dump.poll() is None:
        dump.kill()
    return dump.communicate()[0]


def python_can_round_trip(iface: str) -> dict:
    sent = can.Message(arbitration_id=0x18DAF110, is_extended_id=True, data=bytes(range(8)))
    with can.Bus(interface="socketcan", channel=iface) as rx, \
            can.Bus(interface="socketcan", channel=iface) as tx:
        tx.send(sent)
        got = rx.recv(timeout=5.0)
    if got is None:
        return {}
    return {"id": got.arbitration_id, "extended": got.is_extended_id, "data": got.data.hex(),
            "channel": got.channel}


def posix_shm_round_trip() -> dict:
    """A child process writes through a MAP_SHARED mapping of a /dev/shm file; we read it."""
    path = f"/dev/shm/vcan-probe-{os.getpid()}"
    fd = os.open(path, os.O_CREAT | os.O_RDWR, 0o600)
    os.ftruncate(fd, 4096)
    with mmap.mmap(fd, 4096) as view:
        writer = ("import mmap, os, sys; f = os.open(sys.argv[1], os.O_RDWR); "
                  "m = mmap.mmap(f, 4096); m[:11] = b'shm-written'; m.close()")
        subprocess.run([sys.executable, "-c", writer, path], check=True)
        seen = bytes(view[:11]).decode(errors="replace")
    os.close(fd)
    os.unlink(path)
    fstype = [line.split()[2] for line in open("/proc/mounts") if line.split()[1] == "/dev/shm"]
    return {"seen": seen, "fstype": fstype}


def multicast_round_trip() -> str:
    """What a socket joined to LCM's default group receives of a datagram sent to it (no
    interface chosen: the route decides, as for LCM)."""
    group, port = "239.255.76.67", 7667
    rx = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
    rx.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEADDR, 1)
    rx.bind(("", port))
    rx.setsockopt(socket.IPPROTO_IP, socket.IP_ADD_MEMBERSHIP,
                  struct.pack("4s4s", socket.inet_aton(group), socket.inet_aton("0.0.0.0")))
    rx.settimeout(5.0)
    tx = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
    tx.setsockopt(socket.IPPROTO_IP, socket.IP_MULTICAST_TTL, 0)
    tx.sendto(b"lcm-on-lo", (group, port))
    try:
        return rx.recv(64).decode()
    except socket.timeout:
        return ""
    finally:
        rx.close()
        tx.close()


def mtd_round_trip(tmpdir: str) -> dict:
    info = subprocess.run(["mtd_debug", "info", "/dev/mtd0"], capture_output=True, text=True,
                          check=True).stdout
    fields = dict(re.findall(r"mtd\.(size|erasesize) = (\d+)", info))
    pattern = os.urandom(4096)
    src, back = os.path.join(tmpdir, "mtd-in.bin"), os.path.join(tmpdir, "mtd-out.bin")
    with open(src, "wb") as f:
        f.write(pattern)
    erase = int(fields.get("erasesize", "0"))
    subprocess.run(["mtd_debug", "erase", "/dev/mtd0", "0", str(erase)], check=True,
                   capture_output=True)
    subprocess.run(["mtd_debug", "write", "/dev/mtd0", "0", "4096", src], check=True,
                   capture_output=True)
    subprocess.run(["mtd_debug", "read", "/dev/mtd0", "0", "4096", back], check=True,
                   capture_output=True)
    with open(back, "rb") as f:
        same = f.read() == pattern
    return {"size": int(fields.get("size", "0")), "erasesize": erase, "read_back_equal": same}


def main() -> int:
    tmpdir = sys.argv[1]
    report = {
        "cwd": os.getcwd(),
        "env": dict(os.environ),
        "ifaces": sorted(os.listdir("/sys/class/net")),
        "candump_vcan1": can_utils_round_trip("vcan1", "123#DEADBEEF"),
        "python_can_vcan0": python_can_round_trip("vcan0"),
        "shm": posix_shm_round_trip(),
        "multicast": multicast_round_trip(),
        "mtd": mtd_round_trip(tmpdir),
    }
    print(json.dumps(report))
    print(STDERR_MARKER, file=sys.stderr)
    return EXIT_CODE


if __name__ == "__main__":
    sys.exit(main())
