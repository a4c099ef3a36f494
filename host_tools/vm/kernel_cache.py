"""Kernel and initramfs cache for the vcan VM (stdlib only: runs before the venv exists).

The host kernel has no CAN, so vcan-run boots Debian's own 6.1 kernel under qemu. This module
fetches that kernel's package with apt (never installs it), keeps its vmlinuz and the few
modules the VM needs, and writes a gzip'd newc initramfs holding busybox-static, those modules
and the stage-1 init (init.sh next to this file).

Cache layout (under the cache root, by default `.cache/vcan-vm/` at the repository root):
    <kernel-release>/vmlinuz               the kernel image (bzImage)
    <kernel-release>/vmlinux               the same, uncompressed, when it can boot by PVH
    <kernel-release>/modules/<name>.ko     the needed modules (dependency closure)
    <kernel-release>/initramfs-<key>.gz    initramfs; <key> hashes every input of the build
The initramfs is rebuilt when its key changes (new init.sh, builder, busybox or module set).
"""

import fcntl
import gzip
import hashlib
import io
import lzma
import os
import re
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

HERE = Path(__file__).resolve().parent
INIT_SCRIPT = HERE / "init.sh"
BUSYBOX = Path("/bin/busybox")
META_PACKAGE = "linux-image-amd64"
PACKAGE_RE = re.compile(r"^linux-image-(6\.1\.0-\d+-amd64)$")

# Modules always loaded, in an order that satisfies their dependencies: virtio transport,
# the 9p root filesystem, the virtio-serial ports for the command's streams, then CAN.
BASE_MODULES = (
    "virtio_ring", "virtio", "virtio_pci_modern_dev", "virtio_pci_legacy_dev", "virtio_pci",
    "virtio_console", "netfs", "fscache", "9pnet", "9pnet_virtio", "9p",
    "can", "can-raw", "can-bcm", "can-dev", "vcan",
)
# Loaded only for --mtdram (mtdchar is part of mtd.ko in this kernel).
MTD_MODULES = ("mtd", "mtdram")
SIG_MAGIC = b"~Module signature appended~\n"
XZ_MAGIC = b"\xfd7zXZ\x00"
# Bumped when what _extract_kernel keeps changes, so older caches are refetched.
CACHE_LAYOUT = "4"
STALE_AFTER_S = 600


class CacheError(Exception):
    """The kernel or initramfs could not be prepared; the message says why."""


def default_cache_root() -> Path:
    env = os.environ.get("VCAN_RUN_CACHE")
    if env:
        return Path(env)
    return HERE.parent.parent / ".cache" / "vcan-vm"


def _norm(name: str) -> str:
    return name.replace("-", "_")


def newest_kernel_package(root: Path) -> str:
    """Name of the kernel package Debian's linux-image-amd64 currently depends on.

    apt-cache takes about a second, so the answer is kept until apt's lists change."""
    lists = Path("/var/lib/apt/lists")
    stamp = f"{lists.stat().st_mtime_ns}" if lists.exists() else "none"
    memo = root / "newest-package"
    if memo.exists():
        words = memo.read_text().split()
        if len(words) == 2 and words[0] == stamp:
            return words[1]
    package = _ask_apt()
    memo.write_text(f"{stamp} {package}\n")
    return package


def _apt_update() -> None:
    cmd = ["apt-get", "update", "-qq"]
    if os.geteuid() != 0:
        cmd.insert(0, "sudo")
    subprocess.run(cmd, stdout=subprocess.DEVNULL)


def _ask_apt() -> str:
    try:
        out = subprocess.run(["apt-cache", "depends", META_PACKAGE], check=True,
                             capture_output=True, text=True).stdout
    except (OSError, subprocess.CalledProcessError) as exc:
        raise CacheError(f"apt-cache depends {META_PACKAGE} failed: {exc}") from exc
    for line in out.splitlines():
        words = line.split()
        if len(words) == 2 and words[0] == "Depends:" and PACKAGE_RE.match(words[1]):
            return words[1]
    raise CacheError(f"no linux-image-6.1.0-*-amd64 dependency in 'apt-cache depends {META_PACKAGE}'")


def _modinfo_depends(ko: bytes) -> list:
    """Names in the `depends=` field of a module's .modinfo section."""
    m = re.search(rb"(?:^|\0)depends=([^\0]*)\0", ko)
    if not m or not m.group(1):
        return []
    return [d for d in m.group(1).decode().split(",") if d]


def _read_module(path: Path) -> bytes:
    data = path.read_bytes()
    return lzma.decompress(data) if path.name.endswith(".ko.xz") else data


def _unsigned(ko: bytes) -> bytes:
    """A module without its appended signature: checking Debian's RSA signatures costs about
    0.1 s per module under TCG, and an unsigned module loads all the same (this kernel enforces
    signatures only in lockdown, i.e. under Secure Boot, which the VM does not use)."""
    if not ko.endswith(SIG_MAGIC):
        return ko
    # struct module_signature (12 bytes, big-endian sig_len last) precedes the magic.
    info_end = len(ko) - len(SIG_MAGIC)
    sig_len = int.from_bytes(ko[info_end - 4:info_end], "big")
    return ko[:info_end - 12 - sig_len]


def _uncompressed_kernel(bzimage: bytes):
    """The ELF vmlinux inside a bzImage with an xz payload, if it has a PVH entry note.

    qemu starts such an ELF directly (PVH boot): this skips the kernel's self-decompression,
    which costs about 2.5 s of CPU under TCG, half of a boot. None if not applicable."""
    start = bzimage.find(XZ_MAGIC)
    if start < 0:
        return None
    try:
        elf = lzma.LZMADecompressor(format=lzma.FORMAT_XZ).decompress(bzimage[start:])
    except lzma.LZMAError:
        return None
    # The PVH entry is an ELF note of owner "Xen", type XEN_ELFNOTE_PHYS32_ENTRY (18).
    pvh_note = b"\x04\x00\x00\x00" + b"\x08\x00\x00\x00" + b"\x12\x00\x00\x00Xen\x00"
    if not elf.startswith(b"\x7fELF") or pvh_note not in elf:
        return None
    return elf


def _extract_kernel(package: str, dest: Path) -> None:
    """Download `package`, keep its vmlinuz and the closure of the needed modules in dest."""
    release = PACKAGE_RE.match(package).group(1)
    with tempfile.TemporaryDirectory(prefix="vcan-vm-kernel-", dir=dest.parent) as tmp:
        tmp = Path(tmp)
        try:
            subprocess.run(["apt-get", "download", "-q", "-o", "APT::Sandbox::User=root", package],
                           cwd=tmp, check=True, stdout=subprocess.DEVNULL)
        except (OSError, subprocess.CalledProcessError) as exc:
            raise CacheError(f"apt-get download {package} failed: {exc}") from exc
        debs = list(tmp.glob("*.deb"))
        if len(debs) != 1:
            raise CacheError(f"apt-get download {package} left {len(debs)} .deb files")
        tree = tmp / "tree"
        subprocess.run(["dpkg-deb", "-x", str(debs[0]), str(tree)], check=True)
        by_name = {}
        for ko in (tree / "lib" / "modules" / release / "kernel").rglob("*.ko*"):
            by_name[_norm(ko.name.split(".ko")[0])] = ko
        staging = tmp / "out"
        (staging / "modules").mkdir(parents=True)
        todo = [_norm(m) for m in BASE_MODULES + MTD_MODULES]
        seen = set()
        while todo:
            name = todo.pop()
            if name in seen:
                continue
            seen.add(name)
            if name not in by_name:
                raise CacheError(f"module {name} not found in {package}")
            data = _read_module(by_name[name])
            (staging / "modules" / f"{name}.ko").write_bytes(data)
            todo.extend(_norm(d) for d in _modinfo_depends(data))
        shutil.copy2(tree / "boot" / f"vmlinuz-{release}", staging / "vmlinuz")
        vmlinux = _uncompressed_kernel((staging / "vmlinuz").read_bytes())
        if vmlinux:
            (staging / "vmlinux").write_bytes(vmlinux)
        (staging / "package").write_text(package + "\n")
        (staging / "layout").write_text(CACHE_LAYOUT + "\n")
        if dest.exists():
            shutil.rmtree(dest)
        staging.rename(dest)


def load_order(modules_dir: Path, wanted) -> list:
    """Module names of `wanted` and their dependencies, each after what it depends on."""
    order, done = [], set()

    def visit(name, chain):
        if name in done:
            return
        if name in chain:
            raise CacheError(f"module dependency cycle through {name}")
        path = modules_dir / f"{name}.ko"
        if not path.exists():
            raise CacheError(f"module {name} missing from {modules_dir}")
        for dep in _modinfo_depends(path.read_bytes()):
            visit(_norm(dep), chain | {name})
        done.add(name)
        order.append(name)

    for name in wanted:
        visit(_norm(name), frozenset())
    return order


class _Cpio:
    """Writer of the newc cpio format the kernel unpacks as its initramfs."""

    def __init__(self):
        self.buf = io.BytesIO()
        self.ino = 1

    def _entry(self, name: str, mode: int, data: bytes = b"", rdev=(0, 0)):
        raw = name.encode() + b"\0"
        fields = (self.ino, mode, 0, 0, 1, 0, len(data), 0, 0, rdev[0], rdev[1], len(raw), 0)
        self.ino += 1
        self.buf.write(b"070701" + b"".join(b"%08X" % f for f in fields) + raw)
        self.buf.write(b"\0" * (-(110 + len(raw)) % 4))
        self.buf.write(data + b"\0" * (-len(data) % 4))

    def dir(self, name):
        self._entry(name, 0o040755)

    def file(self, name, data, mode=0o644):
        self._entry(name, 0o100000 | mode, data)

    def symlink(self, name, target):
        self._entry(name, 0o120777, target.encode())

    def chardev(self, name, major, minor):
        self._entry(name, 0o020600, rdev=(major, minor))

    def finish(self) -> bytes:
        self._entry("TRAILER!!!", 0)
        return self.buf.getvalue()


def _initramfs_key(kdir: Path) -> str:
    h = hashlib.sha256()
    for path in [Path(__file__).resolve(), INIT_SCRIPT, BUSYBOX, kdir / "package"]:
        h.update(path.name.encode() + b"\0" + path.read_bytes())
    for ko in sorted((kdir / "modules").iterdir()):
        h.update(ko.name.encode() + b"\0" + ko.read_bytes())
    return h.hexdigest()[:16]


def _write_initramfs(kdir: Path, target: Path) -> None:
    cpio = _Cpio()
    for d in ("bin", "dev", "proc", "sys", "newroot", "modules"):
        cpio.dir(d)
    cpio.chardev("dev/console", 5, 1)
    cpio.chardev("dev/null", 1, 3)
    cpio.file("bin/busybox", BUSYBOX.read_bytes(), 0o755)
    cpio.symlink("bin/sh", "busybox")
    cpio.file("init", INIT_SCRIPT.read_bytes(), 0o755)
    base = load_order(kdir / "modules", BASE_MODULES)
    mtd = [m for m in load_order(kdir / "modules", MTD_MODULES) if m not in base]
    cpio.file("modules/base.order", ("\n".join(base) + "\n").encode())
    cpio.file("modules/mtd.order", ("\n".join(mtd) + "\n").encode())
    for ko in sorted((kdir / "modules").iterdir()):
        cpio.file(f"modules/{ko.name}", _unsigned(ko.read_bytes()))
    tmp = target.with_suffix(".tmp")
    tmp.write_bytes(gzip.compress(cpio.finish(), compresslevel=6, mtime=0))
    tmp.rename(target)


def prepare(cache_root: Path = None, log=sys.stderr):
    """Return (vmlinuz, initramfs) paths, downloading/building whatever is missing or stale.

    Safe to call from several processes at once (a lock file serialises the builders). Prints
    one progress line to `log` when it has to build something; runs `apt-get update` if apt
    does not know or can no longer fetch the kernel package.
    """
    root = Path(cache_root) if cache_root else default_cache_root()
    root.mkdir(parents=True, exist_ok=True)
    with open(root / ".lock", "w") as lock:
        fcntl.flock(lock, fcntl.LOCK_EX)
        built = False
        try:
            package = newest_kernel_package(root)
        except CacheError:
            cached = sorted(root.glob("6.1.0-*-amd64/package"))
            if cached:
                package = cached[-1].read_text().strip()
            else:
                _apt_update()  # a fresh machine may have no package lists yet
                package = newest_kernel_package(root)
        kdir = root / PACKAGE_RE.match(package).group(1)
        layout = kdir / "layout"
        if not layout.exists() or layout.read_text().strip() != CACHE_LAYOUT:
            print(f"vcan-run: first use: fetching {package} and building the VM initramfs "
                  f"into {root} (about 20 s, once) ...", file=log, flush=True)
            built = True
            try:
                _extract_kernel(package, kdir)
            except CacheError:
                _apt_update()  # stale lists name a package the mirror no longer has
                package = newest_kernel_package(root)
                kdir = root / PACKAGE_RE.match(package).group(1)
                _extract_kernel(package, kdir)
        initramfs = kdir / f"initramfs-{_initramfs_key(kdir)}.gz"
        if not initramfs.exists():
            if not built:
                print(f"vcan-run: inputs changed: rebuilding {initramfs.name}", file=log, flush=True)
                built = True
            # Older builds go once no starting VM can still be about to read them.
            for old in kdir.glob("initramfs-*.gz"):
                if time.time() - old.stat().st_mtime > STALE_AFTER_S:
                    old.unlink()
            _write_initramfs(kdir, initramfs)
        vmlinux = kdir / "vmlinux"
        return (vmlinux if vmlinux.exists() else kdir / "vmlinuz"), initramfs


if __name__ == "__main__":
    t0 = time.monotonic()
    try:
        kernel, initrd = prepare()
    except CacheError as exc:
        sys.exit(f"vcan-vm cache: {exc}")
    print(f"vcan-vm cache: {kernel} and {initrd} ready ({time.monotonic() - t0:.1f} s)")
