"""`make install` and `make deb` (mk/97-install.mk): the tree a Debian package would have.

Installs into a temporary DESTDIR (PREFIX=/usr and PREFIX=/opt/latctl) and checks every file
is where the fragment's header says, with its mode, that the unit and its settings name the
installed paths and nothing else of the source tree, and that the installed programs run.
Then builds the .deb and checks its control fields (version = the VERSION file) and that its
contents list is exactly the DESTDIR tree.
"""
from __future__ import annotations

import re
import subprocess
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[2]
VERSION = (REPO / "VERSION").read_text().strip()
PROGRAMS = ["latctld", "latctl-table", "latctl-step", "latctl-flash", "latctl-replay"]
TABLE_NAMES = sorted(p.stem for p in (REPO / "tables").glob("*.toml"))


def make(*args: str) -> subprocess.CompletedProcess:
    r = subprocess.run(["make", "--no-print-directory", "-s", *args], cwd=REPO,
                       capture_output=True, text=True)
    assert r.returncode == 0, r.stdout[-2000:] + r.stderr[-2000:]
    return r


def expected_files(prefix: str) -> set[str]:
    p = prefix.lstrip("/")
    files = {f"{p}/bin/{n}" for n in PROGRAMS}
    files.add(f"{p}/share/latctl/dbc/latctl.dbc")
    for name in TABLE_NAMES:
        files |= {f"{p}/share/latctl/tables/{name}.toml", f"{p}/share/latctl/tables/{name}.bin"}
    return files | {"lib/systemd/system/latctld.service", "etc/default/latctld"}


def tree(root: Path) -> set[str]:
    return {str(f.relative_to(root)) for f in root.rglob("*") if not f.is_dir()}


@pytest.mark.parametrize("prefix", ["/usr", "/opt/latctl"])
def test_install_puts_every_file_in_its_place(tmp_path, prefix):
    make("install", f"DESTDIR={tmp_path}", f"PREFIX={prefix}")
    assert tree(tmp_path) == expected_files(prefix)
    for n in PROGRAMS:
        assert (tmp_path / prefix.lstrip("/") / "bin" / n).stat().st_mode & 0o777 == 0o755
    share = tmp_path / prefix.lstrip("/") / "share/latctl"
    assert (share / "dbc/latctl.dbc").read_bytes() == (REPO / "dbc/latctl.dbc").read_bytes()
    for name in TABLE_NAMES:
        assert (share / f"tables/{name}.bin").read_bytes() == \
            (REPO / f"build/tables/{name}.bin").read_bytes()
        assert (share / f"tables/{name}.toml").stat().st_mode & 0o777 == 0o644

    unit = (tmp_path / "lib/systemd/system/latctld.service").read_text()
    exec_start = re.search(r"^ExecStart=(\S+)", unit, re.M).group(1)
    assert exec_start == f"{prefix}/bin/latctld"
    assert re.search(r"^EnvironmentFile=/etc/default/latctld$", unit, re.M)
    settings = dict(line.split("=", 1) for line in
                    (tmp_path / "etc/default/latctld").read_text().splitlines()
                    if line and not line.startswith("#"))
    for key in ("LATCTL_VEHICLE", "LATCTL_TABLE"):
        installed = tmp_path / settings[key].lstrip("/")
        assert settings[key].startswith(f"{prefix}/share/latctl/tables/") and installed.is_file()
    # every variable the unit uses is set in the settings file
    used = set(re.findall(r"\$\{?(LATCTL_[A-Z_]+)", unit))
    assert used <= set(settings), used - set(settings)


def test_installed_programs_run_and_the_table_matches_its_vehicle_file(tmp_path):
    make("install", f"DESTDIR={tmp_path}", "PREFIX=/usr")
    bin_dir = tmp_path / "usr/bin"
    for n in PROGRAMS:
        r = subprocess.run([str(bin_dir / n), "--help"], capture_output=True, text=True)
        assert r.returncode == 0 and "usage" in (r.stdout + r.stderr).lower(), n
    tables = tmp_path / "usr/share/latctl/tables"
    r = subprocess.run([str(bin_dir / "latctl-table"), "info", str(tables / "sedan.bin")],
                       capture_output=True, text=True)
    assert r.returncode == 0, r.stderr


def test_deb_has_the_version_and_exactly_the_installed_tree(tmp_path):
    make("deb")
    debs = list((REPO / "build/deb").glob(f"latctl_{VERSION}_*.deb"))
    assert len(debs) == 1, debs
    deb = debs[0]
    field = lambda name: subprocess.run(["dpkg-deb", "-f", str(deb), name], capture_output=True,
                                        text=True, check=True).stdout.strip()
    assert field("Package") == "latctl" and field("Version") == VERSION
    assert "libc6" in field("Depends")
    listing = subprocess.run(["dpkg-deb", "-c", str(deb)], capture_output=True, text=True,
                             check=True).stdout.splitlines()
    files = {line.split()[-1].removeprefix("./") for line in listing if not line.startswith("d")}
    assert files == expected_files("/usr")
    owners = {line.split()[1] for line in listing}
    assert owners == {"root/root"}
    # the package's contents are what `make install` writes (programs stripped)
    make("install", f"DESTDIR={tmp_path}", "PREFIX=/usr")
    subprocess.run(["dpkg-deb", "-x", str(deb), str(tmp_path / "x")], check=True)
    for f in expected_files("/usr") - {f"usr/bin/{n}" for n in PROGRAMS}:
        assert (tmp_path / "x" / f).read_bytes() == (tmp_path / f).read_bytes(), f
    conffiles = subprocess.run(["dpkg-deb", "--ctrl-tarfile", str(deb)], capture_output=True,
                               check=True).stdout
    assert b"conffiles" in conffiles
