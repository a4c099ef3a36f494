"""The source tree this package is installed from (an editable install: `pip install -e
host_tools/python`): the built binaries, the DBC and the tables are found relative to it.
Standard library only, so the vcan harness can use it inside the VM."""

from __future__ import annotations

from pathlib import Path


def repo_root() -> Path:
    return Path(__file__).resolve().parents[3]


def built_binary(name: str) -> Path:
    """build/bin/NAME of this tree (make all builds it)."""
    return repo_root() / "build" / "bin" / name
